// progress.h's JSON lines: a line as each stage begins and ends, lines within a stage at most
// every half second, fractions of the whole chain that never decrease.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <chrono>
#include <sstream>
#include <thread>

#include "dingdent/common/progress.h"

namespace dingdent {
namespace {

std::vector<nlohmann::json> jsonLines(const std::string& text) {
  std::vector<nlohmann::json> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(nlohmann::json::parse(line));
  return lines;
}

TEST(ProgressLines, StagesAndRateLimitedFractionsOfTheChain) {
  progress::setOutput(progress::Output::Json);
  ::testing::internal::CaptureStderr();
  progress::beginStage("a", 0, 2);
  progress::stageFraction(0.1);  // too soon after the stage's first line: not written
  std::this_thread::sleep_for(std::chrono::milliseconds(600));
  progress::stageFraction(0.5);
  progress::endStage();
  progress::beginStage("b", 1, 2);
  progress::stageFraction(0.2);  // too soon again
  progress::stageFraction(-3.0);  // out of range: clamped, and never below what was written
  progress::endStage();
  const auto lines = jsonLines(::testing::internal::GetCapturedStderr());
  progress::setOutput(progress::Output::None);
  ASSERT_EQ(lines.size(), 5u);
  const std::pair<const char*, double> expected[] = {{"a", 0.0}, {"a", 0.25}, {"a", 0.5}, {"b", 0.5}, {"b", 1.0}};
  double seconds = 0.0;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    EXPECT_EQ(lines[i]["stage"], expected[i].first) << i;
    EXPECT_DOUBLE_EQ(lines[i]["fraction"].get<double>(), expected[i].second) << i;
    EXPECT_GE(lines[i]["seconds"].get<double>(), seconds) << i;
    seconds = lines[i]["seconds"].get<double>();
  }
  EXPECT_GE(lines[1]["seconds"].get<double>(), 0.5);
}

TEST(ProgressLines, NothingWithoutAnOutput) {
  progress::setOutput(progress::Output::None);
  ::testing::internal::CaptureStderr();
  progress::beginStage("a", 0, 1);
  progress::stageFraction(0.5);
  progress::endStage();
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
}

}  // namespace
}  // namespace dingdent
