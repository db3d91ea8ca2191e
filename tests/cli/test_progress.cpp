// --progress json: one JSON object per line on stderr (stage, fraction of the chain,
// seconds), fractions never decreasing and ending at 1; without the option and without a
// terminal nothing new is printed.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <fstream>
#include <set>
#include <sstream>

#include "cli_fixture.h"

using namespace dingdent::test;
namespace fs = std::filesystem;

namespace {

std::vector<std::string> linesOf(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

TEST(Progress, JsonLinesParseAndFractionsNeverDecrease) {
  TempDir dir;
  writeTextFile(dir / "panel.xyz", planeXyz(false));
  const auto r = runDingdent("-q run " + quote(dir / "panel.xyz") + " --output " + quote(dir / "out") +
                             " --no-html --progress json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto lines = linesOf(r.err);
  ASSERT_FALSE(lines.empty()) << "no progress line";
  double last_fraction = 0.0, last_seconds = 0.0;
  std::set<std::string> stages;
  for (const auto& line : lines) {
    SCOPED_TRACE(line);
    nlohmann::json j;
    ASSERT_NO_THROW(j = nlohmann::json::parse(line));  // with -q, every stderr line is progress
    ASSERT_TRUE(j.at("stage").is_string());
    ASSERT_TRUE(j.at("fraction").is_number());
    ASSERT_TRUE(j.at("seconds").is_number());
    const double fraction = j["fraction"].get<double>(), seconds = j["seconds"].get<double>();
    EXPECT_GE(fraction, 0.0);
    EXPECT_LE(fraction, 1.0);
    EXPECT_GE(fraction, last_fraction) << "a fraction decreased";
    EXPECT_GE(seconds, last_seconds) << "time went backwards";
    last_fraction = fraction;
    last_seconds = seconds;
    stages.insert(j["stage"].get<std::string>());
  }
  EXPECT_DOUBLE_EQ(last_fraction, 1.0);
  // Every stage that ran appears, by the name report.json gives it (its tag, else its type).
  std::ifstream in(dir / "out" / "report.json");
  const auto report = nlohmann::json::parse(in);
  std::size_t ran = 0;
  for (const auto& stage : report["stages"]) {
    if (stage.contains("skipped")) continue;
    ++ran;
    const std::string name = stage.contains("tag") ? stage["tag"].get<std::string>() : stage["name"].get<std::string>();
    EXPECT_EQ(stages.count(name), 1u) << name << " has no progress line";
  }
  EXPECT_GE(lines.size(), 2 * ran) << "a line as each stage begins and ends";
}

TEST(Progress, NothingNewWithoutTheOptionOrATerminal) {
  TempDir dir;
  writeTextFile(dir / "panel.xyz", planeXyz(false));
  const auto quiet = runDingdent("-q run " + quote(dir / "panel.xyz") + " --output " + quote(dir / "out") + " --no-html");
  ASSERT_EQ(quiet.exit_code, 0) << quiet.err;
  EXPECT_EQ(quiet.err, "");
  const auto normal = runDingdent("run " + quote(dir / "panel.xyz") + " --output " + quote(dir / "out") + " --no-html");
  ASSERT_EQ(normal.exit_code, 0) << normal.err;
  for (const auto& line : linesOf(normal.err)) {
    EXPECT_NE(line.front(), '{') << line;
    EXPECT_EQ(line.find("% after"), std::string::npos) << line;
  }
}

TEST(Progress, OnlyJsonIsAnOption) {
  TempDir dir;
  writeTextFile(dir / "panel.xyz", planeXyz(false));
  const auto r = runDingdent("run " + quote(dir / "panel.xyz") + " --output " + quote(dir / "out") + " --progress xml");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(lineCount(r.err), 1) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

}  // namespace
