// Which side is outside when no --viewpoint is given: the crown, the fallback for a flat
// panel, and a file's normals that face the concave side (pipeline/outside.h).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "cli_fixture.h"
#include "dingdent/io/scan_reader.h"

using namespace dingdent;
using namespace dingdent::test;
namespace fs = std::filesystem;

namespace {
// A door-like vertical panel, 200 x 150 mm at 2 mm, its normal along x: a cap of a 1500 mm
// sphere bulging toward `side` x (so its outside is there), noise 0.03 mm. With normals,
// each normal is (normal_side, 0, 0).
std::string doorXyz(float side, float normal_side = 0.0f) {
  std::mt19937 rng(3);
  std::normal_distribution<float> noise(0.0f, 0.03f);
  const float r = 1500.0f;
  std::ostringstream os;
  for (float y = -100.0f; y <= 100.0f; y += 2.0f)
    for (float z = -75.0f; z <= 75.0f; z += 2.0f) {
      const float x = side * (std::sqrt(r * r - y * y - z * z) - r) + noise(rng);
      os << x << " " << y << " " << z;
      if (normal_side != 0.0f) os << " " << normal_side << " 0 0";
      os << "\n";
    }
  return os.str();
}

const char* kNormalsChain = "- type: filters.normals\n- type: writers.ply\n  filename: cloud.ply\n";
const char* kWriteChain = "- type: writers.ply\n  filename: cloud.ply\n";

struct Outcome {
  CommandResult run;
  std::string source;
  float mean_nx = 0.0f;
};

Outcome runOn(const TempDir& dir, const std::string& name, const std::string& xyz, const char* chain) {
  writeTextFile(dir / (name + ".xyz"), xyz);
  writeTextFile(dir / (name + ".yaml"), chain);
  Outcome o;
  o.run = runDingdent("run " + quote(dir / (name + ".xyz")) + " --config " + quote(dir / (name + ".yaml")) + " --output " +
                      quote(dir / name));
  if (o.run.exit_code != 0) return o;
  o.source = nlohmann::json::parse(readTextFile(dir / name / "report.json")).value("viewpoint_source", "");
  const io::Scan out = io::readScan((dir / name / "cloud.ply").string());
  for (const auto& p : *out.cloud) o.mean_nx += p.normal_x / static_cast<float>(out.cloud->size());
  return o;
}
}  // namespace

TEST(OutsideEvidence, ACrownedDoorWithoutViewpointFacesItsConvexSideEitherWay) {
  TempDir dir;
  for (float side : {1.0f, -1.0f}) {  // the least-principal-axis heuristic would say +x for both
    SCOPED_TRACE(side);
    const Outcome o = runOn(dir, side > 0 ? "right" : "left", doorXyz(side), kNormalsChain);
    ASSERT_EQ(o.run.exit_code, 0) << o.run.err;
    EXPECT_EQ(o.source, "panel crown");
    EXPECT_GT(side * o.mean_nx, 0.95f) << "normals on the convex side";
    EXPECT_NE(o.run.err.find("the outside is the panel's convex side (crown sagitta"), std::string::npos) << o.run.err;
    EXPECT_EQ(o.run.err.find("warning"), std::string::npos) << o.run.err;
  }
}

TEST(OutsideEvidence, AFlatPanelFallsBackToTheHeuristicAndSaysSo) {
  TempDir dir;
  writeTextFile(dir / "flat.xyz", planeXyz(false));
  writeTextFile(dir / "chain.yaml", kNormalsChain);
  const auto r = runDingdent("run " + quote(dir / "flat.xyz") + " --config " + quote(dir / "chain.yaml") + " --output " +
                             quote(dir / "o"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("too flat to tell its outside (crown sagitta"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("no viewpoint given"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--viewpoint"), std::string::npos) << r.err;
  const auto report = nlohmann::json::parse(readTextFile(dir / "o" / "report.json"));
  EXPECT_EQ(report["viewpoint_source"], "heuristic (least principal axis, +z side)");
  EXPECT_EQ(report["stages"][0]["crown"]["decided"], false) << report.dump(1);
}

TEST(OutsideEvidence, FileNormalsOnTheConcaveSideAreKeptWithOneWarningNamingViewpoint) {
  TempDir dir;
  // Bulging toward +x, normals toward -x: the file says the panel is seen from inside.
  Outcome o = runOn(dir, "concave", doorXyz(1.0f, -1.0f), kWriteChain);
  ASSERT_EQ(o.run.exit_code, 0) << o.run.err;
  EXPECT_EQ(o.source, "file normals");
  EXPECT_LT(o.mean_nx, -0.99f) << "the file's normals are kept";
  const std::string warning = "warning: the file's normals face the panel's concave side";
  const auto at = o.run.err.find(warning);
  ASSERT_NE(at, std::string::npos) << o.run.err;
  EXPECT_EQ(o.run.err.find(warning, at + 1), std::string::npos) << "one line: " << o.run.err;
  const std::string line = o.run.err.substr(at, o.run.err.find('\n', at) - at);
  EXPECT_NE(line.find("--viewpoint"), std::string::npos) << line;
  // Re-estimated normals follow the file's side, not the crown's.
  o = runOn(dir, "concave_again", doorXyz(1.0f, -1.0f), kNormalsChain);
  ASSERT_EQ(o.run.exit_code, 0) << o.run.err;
  EXPECT_EQ(o.source, "file normals");
  EXPECT_LT(o.mean_nx, -0.95f);
  // Normals on the convex side: no warning.
  o = runOn(dir, "convex", doorXyz(1.0f, 1.0f), kWriteChain);
  ASSERT_EQ(o.run.exit_code, 0) << o.run.err;
  EXPECT_EQ(o.run.err.find("concave"), std::string::npos) << o.run.err;
}

// A camera's own frame, written as loose points (its invalid pixels dropped): a flat,
// tilted panel 500 mm in front of a pinhole at the origin has no crown and no background, but
// its points' rays leave the origin on a pixel grid. The outside faces the camera, and the
// report names that evidence. Moved 30 mm off the origin, the same points say nothing of it.
TEST(OutsideEvidence, ACamerasLooseCloudFacesTheCameraAtTheOrigin) {
  auto cameraXyz = [](float shift) {
    std::mt19937 rng(9);
    std::normal_distribution<float> noise(0.0f, 0.05f);
    std::bernoulli_distribution lost(0.1);
    std::ostringstream os;
    for (int v = 0; v < 120; ++v)
      for (int u = 0; u < 160; ++u) {
        if (lost(rng)) continue;
        const float rx = (u - 80.0f) / 400.0f, ry = (v - 60.0f) / 400.0f;
        const float t = 500.0f / (1.0f - 0.2f * rx - 0.15f * ry) + noise(rng);
        os << rx * t + shift << " " << ry * t << " " << t << "\n";
      }
    return os.str();
  };
  TempDir dir;
  const Outcome camera = runOn(dir, "camera", cameraXyz(0.0f), kNormalsChain);
  ASSERT_EQ(camera.run.exit_code, 0) << camera.run.err;
  EXPECT_EQ(camera.source, "sensor frame (rays from the origin on a pixel grid)");
  const io::Scan out = io::readScan((dir / "camera" / "cloud.ply").string());
  float mean_nz = 0.0f;
  for (const auto& p : *out.cloud) mean_nz += p.normal_z / static_cast<float>(out.cloud->size());
  EXPECT_LT(mean_nz, -0.9f) << "the normals should face the camera at the origin (the panel lies at z ~ 500)";
  const Outcome moved = runOn(dir, "moved", cameraXyz(30.0f), kNormalsChain);
  ASSERT_EQ(moved.run.exit_code, 0) << moved.run.err;
  EXPECT_NE(moved.source, "sensor frame (rays from the origin on a pixel grid)");
}

// A flat panel with a hemmed border and nothing else to go by: the border drops 3 mm toward
// +x all the way round, so the outside is -x (the heuristic would have said +x), and the
// report names the roll as the evidence.
TEST(OutsideEvidence, AFlatHemmedPanelFacesAwayFromItsRoll) {
  std::mt19937 rng(4);
  std::normal_distribution<float> noise(0.0f, 0.03f);
  std::ostringstream os;
  const float roll = 3.0f;
  for (float y = -100.0f; y <= 100.0f; y += 1.0f)
    for (float z = -75.0f; z <= 75.0f; z += 1.0f) {
      const float d = std::max(0.0f, std::min(100.0f - std::abs(y), 75.0f - std::abs(z)));
      const float drop = d < roll ? roll - std::sqrt(std::max(0.0f, roll * roll - (roll - d) * (roll - d))) : 0.0f;
      os << drop + noise(rng) << " " << y << " " << z << "\n";
    }
  TempDir dir;
  const Outcome o = runOn(dir, "hemmed", os.str(), kNormalsChain);
  ASSERT_EQ(o.run.exit_code, 0) << o.run.err;
  EXPECT_EQ(o.source, "panel border roll");
  EXPECT_LT(o.mean_nx, -0.9f) << "normals on the side away from the roll";
  EXPECT_NE(o.run.err.find("a hem rolls inward"), std::string::npos) << o.run.err;
}

// A flat panel, no hem, nothing behind it: 1% of its points came back late (0.3-3 mm behind
// it as the scanner on -x saw it, so toward +x). The outside is -x, from the range errors.
TEST(OutsideEvidence, AFlatPanelFacesAwayFromItsStrayRanges) {
  std::mt19937 rng(6);
  std::normal_distribution<float> noise(0.0f, 0.02f);
  std::bernoulli_distribution late(0.01);
  std::uniform_real_distribution<float> how_late(0.3f, 3.0f);
  std::ostringstream os;
  for (float y = -100.0f; y <= 100.0f; y += 1.0f)
    for (float z = -75.0f; z <= 75.0f; z += 1.0f) os << noise(rng) + (late(rng) ? how_late(rng) : 0.0f) << " " << y << " " << z << "\n";
  TempDir dir;
  const Outcome o = runOn(dir, "late", os.str(), kNormalsChain);
  ASSERT_EQ(o.run.exit_code, 0) << o.run.err;
  EXPECT_EQ(o.source, "range errors behind the surface");
  EXPECT_LT(o.mean_nx, -0.9f) << "normals on the side away from the late points";
}
