// --progress json: one JSON object per line on stderr (stage, fraction of the chain,
// seconds), fractions never decreasing and ending at 1; without the option and without a
// terminal nothing new is printed.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <fstream>
#include <map>
#include <random>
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

namespace {

// A noisy 160 x 160 mm plane at 0.5 mm spacing (102 400 points): enough for several progress
// updates from inside the outlier filter (every 16 Ki points per thread) and ball pivoting.
std::string largePlaneXyz() {
  std::mt19937 rng(7);
  std::normal_distribution<float> noise(0.0f, 0.02f);
  std::ostringstream os;
  for (int j = 0; j < 320; ++j)
    for (int i = 0; i < 320; ++i) os << i * 0.5f << ' ' << j * 0.5f << ' ' << noise(rng) << '\n';
  return os.str();
}

std::vector<nlohmann::json> jsonLines(const std::string& text) {
  std::vector<nlohmann::json> out;
  for (const auto& line : linesOf(text)) {
    SCOPED_TRACE(line);
    nlohmann::json j;
    EXPECT_NO_THROW(j = nlohmann::json::parse(line)) << "not a JSON line";
    out.push_back(j);
  }
  return out;
}

// Within a long stage, updates between its first line (as it begins) and its last (as it
// ends), not only those two.
TEST(Progress, LongStagesReportFromInside) {
  TempDir dir;
  writeTextFile(dir / "plane.xyz", largePlaneXyz());
  const auto r = runDingdent("-q run " + quote(dir / "plane.xyz") + " --output " + quote(dir / "out") +
                             " --no-html --progress json --progress-interval 0");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::map<std::string, std::vector<double>> by_stage;
  for (const auto& j : jsonLines(r.err)) by_stage[j.at("stage").get<std::string>()].push_back(j.at("fraction").get<double>());
  for (const char* stage : {"filters.statistical_outlier", "surface.ball_pivoting"}) {
    SCOPED_TRACE(stage);
    const auto& f = by_stage[stage];
    ASSERT_GE(f.size(), 2u);
    std::set<double> inside;
    for (double v : f)
      if (v > f.front() && v < f.back()) inside.insert(v);
    EXPECT_GE(inside.size(), 2u) << "fewer than two distinct updates from inside the stage";
  }
}

// `batch --progress json`: every stderr line is JSON; each scan's progress lines name it
// (scan_index in the sorted folder, scan) and never go back; each scan ends with a status line.
TEST(Progress, BatchWritesEachScansProgressAsJsonLines) {
  TempDir dir;
  std::filesystem::create_directories(dir / "in");
  writeTextFile(dir / "in" / "a.xyz", planeXyz(false));
  writeTextFile(dir / "in" / "b.xyz", planeXyz(false, 1.0f, 3));
  const auto r = runDingdent("batch " + quote(dir / "in") + " --output " + quote(dir / "out") + " -j 2 --progress json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::map<long long, std::string> names;
  std::map<long long, double> last_fraction;
  std::map<long long, std::string> status;
  std::map<long long, std::set<std::string>> stages;
  for (const auto& j : jsonLines(r.err)) {
    SCOPED_TRACE(j.dump());
    const long long index = j.at("scan_index").get<long long>();
    const std::string scan = j.at("scan").get<std::string>();
    if (names.count(index)) EXPECT_EQ(names[index], scan) << "one index, two names";
    names[index] = scan;
    EXPECT_TRUE(j.at("seconds").is_number());
    if (j.contains("status")) {
      EXPECT_FALSE(status.count(index)) << "two status lines";
      status[index] = j["status"].get<std::string>();
      continue;
    }
    EXPECT_FALSE(status.count(index)) << "progress after the scan's status line";
    const double fraction = j.at("fraction").get<double>();
    EXPECT_GE(fraction, last_fraction[index]) << "a scan's fraction decreased";
    last_fraction[index] = fraction;
    stages[index].insert(j.at("stage").get<std::string>());
  }
  EXPECT_EQ(names, (std::map<long long, std::string>{{0, "a.xyz"}, {1, "b.xyz"}}));
  EXPECT_EQ(status, (std::map<long long, std::string>{{0, "ok"}, {1, "ok"}}));
  for (long long i : {0LL, 1LL}) {
    EXPECT_DOUBLE_EQ(last_fraction[i], 1.0) << "scan " << i;
    EXPECT_TRUE(stages[i].count("surface.ball_pivoting")) << "scan " << i;
  }
  // The scans' own logs keep their usual lines and get no JSON.
  const std::string log = readTextFile(dir / "out" / "a.log");
  EXPECT_NE(log.find("filters.statistical_outlier"), std::string::npos) << log;
  EXPECT_EQ(log.find("{\"fraction\""), std::string::npos) << log;
}

}  // namespace
