// Wrong units are refused, not analysed: a scan in metres read as millimetres is smaller
// than --min-size (or its points impossibly close), which gives exit 2 and one line naming
// the units it looks like and the option to give; units stated in a PLY or PCD header
// comment are honoured.
#include <gtest/gtest.h>

#include <random>
#include <sstream>

#include "cli_fixture.h"

using namespace dingdent::test;
namespace fs = std::filesystem;

namespace {

// A noisy, gently curved 300 x 300 mm sheet sampled every 1.5 mm (40 000 points), its
// coordinates written in metres.
std::vector<std::array<double, 3>> sheetInMetres() {
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.02e-3);
  std::vector<std::array<double, 3>> points;
  for (int j = 0; j < 200; ++j)
    for (int i = 0; i < 200; ++i) {
      const double x = 1.5e-3 * i, y = 1.5e-3 * j;
      points.push_back({x, y, 0.3 * (x - 0.15) * (x - 0.15) + noise(rng)});
    }
  return points;
}

std::string xyzText(const std::vector<std::array<double, 3>>& points) {
  std::ostringstream os;
  os.precision(9);
  for (const auto& p : points) os << p[0] << ' ' << p[1] << ' ' << p[2] << '\n';
  return os.str();
}

std::string plyText(const std::vector<std::array<double, 3>>& points, const std::string& comment) {
  std::ostringstream os;
  os << "ply\nformat ascii 1.0\n" << comment << "element vertex " << points.size()
     << "\nproperty float x\nproperty float y\nproperty float z\nend_header\n" << xyzText(points);
  return os.str();
}

std::string pcdText(const std::vector<std::array<double, 3>>& points, const std::string& comment) {
  std::ostringstream os;
  os << "# .PCD v0.7 - Point Cloud Data file format\n" << comment << "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\n"
     << "COUNT 1 1 1\nWIDTH " << points.size() << "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << points.size()
     << "\nDATA ascii\n" << xyzText(points);
  return os.str();
}

void expectUnitsRefused(const CommandResult& r, const std::string& says) {
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(lineCount(r.err), 1) << r.err;
  EXPECT_EQ(r.err.rfind("dingdent: error: ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find(says), std::string::npos) << r.err;
}

class Units : public ::testing::Test {
protected:
  CommandResult run(const fs::path& input, const std::string& args = "") {
    return runDingdent("run " + quote(input) + " --output " + quote(dir / "out") + " --no-html " + args);
  }
  TempDir dir;
};

TEST_F(Units, AMetreScaleCloudWithoutUnitsIsRefused) {
  writeTextFile(dir / "sheet.xyz", xyzText(sheetInMetres()));
  const auto r = run(dir / "sheet.xyz");
  expectUnitsRefused(r, "look like metres: give --units m");
  EXPECT_NE(r.err.find("smaller than --min-size"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out"));
  // With the option the same file is a 300 mm sheet, analysed as usual.
  const auto ok = run(dir / "sheet.xyz", "-q --units m");
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_TRUE(fs::exists(dir / "out" / "report.json"));
}

TEST_F(Units, PointsImpossiblyCloseAreRefused) {
  // 1 x 1 mm with 90 000 points: 3 micrometres apart, with a --min-size it passes.
  std::ostringstream os;
  for (int j = 0; j < 300; ++j)
    for (int i = 0; i < 300; ++i) os << i / 300.0 << ' ' << j / 300.0 << " 0\n";
  writeTextFile(dir / "dense.xyz", os.str());
  expectUnitsRefused(run(dir / "dense.xyz", "--min-size 0.2"), "apart, finer than any scanner samples");
}

TEST_F(Units, UnitsStatedInTheHeaderAreHonoured) {
  const auto points = sheetInMetres();
  const std::pair<std::string, std::string> files[] = {
      {"units.ply", plyText(points, "comment units m\n")},
      {"unit.ply", plyText(points, "comment Unit: metres\n")},
      {"units.pcd", pcdText(points, "# units m\n")},
      {"unit.pcd", pcdText(points, "# unit: m\n")}};
  for (const auto& [name, text] : files) {
    SCOPED_TRACE(name);
    writeTextFile(dir / name, text);
    const auto r = run(dir / name);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.err.find("the header states the units"), std::string::npos) << r.err;
    EXPECT_TRUE(fs::exists(dir / "out" / "report.json"));
  }
  // Without the comment the same PLY is refused; a comment that states millimetres keeps it so.
  writeTextFile(dir / "plain.ply", plyText(points, "comment made by a test\n"));
  expectUnitsRefused(run(dir / "plain.ply"), "look like metres");
  writeTextFile(dir / "mm.ply", plyText(points, "comment units mm\n"));
  expectUnitsRefused(run(dir / "mm.ply"), "in the file's units (mm)");
  // --units given explicitly wins over the header, with a warning.
  writeTextFile(dir / "stated.ply", plyText(points, "comment units mm\n"));
  const auto forced = run(dir / "stated.ply", "--units m");
  EXPECT_EQ(forced.exit_code, 0) << forced.err;
  EXPECT_NE(forced.err.find("--units m overrides it"), std::string::npos) << forced.err;
}

// PCL's own sample scene is in metres: 207 k points that the voxel grid used to reduce to 13.
TEST_F(Units, PclsMetreScaleSampleIsRefusedWithoutUnits) {
  DINGDENT_REQUIRE_SHARED_DATA("table_scene_mug_stereo_textured.pcd");
  const auto r = run(sharedDataDir() / "table_scene_mug_stereo_textured.pcd");
  expectUnitsRefused(r, "look like metres: give --units m");
}

}  // namespace
