#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "dingdent/common/error.h"
#include "dingdent/evaluation/detection_report.h"
#include "dingdent/evaluation/ground_truth.h"
#include "test_support.h"

using namespace dingdent::evaluation;
using dingdent::test::TempDir;
using dingdent::test::writeTextFile;

namespace {
std::string problemOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const dingdent::InputError& e) {
    return e.problem();
  }
  return "no error";
}
}  // namespace

TEST(GroundTruthFile, RoundTrips) {
  TempDir dir;
  GroundTruth t;
  TruthDeformation d;
  d.type = "ding";
  d.center = {1.5, -2.25, 3};
  d.radius_mm = 5;
  d.depth_mm = 10;
  d.profile = "cosine";
  t.deformations = {d};
  t.min_size_mm = 5;
  t.max_size_mm = 30;
  t.viewpoint = Eigen::Vector3d(0, 0, 900);
  writeGroundTruth((dir / "a.truth.json").string(), t);
  const GroundTruth r = readGroundTruth((dir / "a.truth.json").string());
  ASSERT_EQ(r.deformations.size(), 1u);
  EXPECT_EQ(r.deformations[0].type, "ding");
  EXPECT_EQ(r.deformations[0].center, d.center);
  EXPECT_EQ(r.deformations[0].radius_mm, 5);
  EXPECT_EQ(r.deformations[0].depth_mm, 10);
  EXPECT_EQ(r.min_size_mm, 5);
  EXPECT_EQ(r.max_size_mm, 30);
  ASSERT_TRUE(r.viewpoint.has_value());
  EXPECT_EQ(r.viewpoint->z(), 900);
  EXPECT_EQ(r.noise_sigma_mm, 0.0);  // not set: unknown
}

TEST(GroundTruthFile, NoiseSigmaRoundTripsBesideEveryOldKey) {
  TempDir dir;
  GroundTruth t;
  TruthDeformation d;
  d.type = "dent";
  d.center = {1, 2, 3};
  d.radius_mm = 12.5;
  d.depth_mm = 0.5;
  d.profile = "cosine";
  d.minor_radius_mm = 6;
  d.orientation_deg = 30;
  d.normal = {0, 0, 1};
  t.deformations = {d};
  t.min_size_mm = 8;
  t.max_size_mm = 50;
  t.viewpoint = Eigen::Vector3d(60, -120, 650);
  t.scan = "a.ply";
  t.noise_sigma_mm = 0.12;
  const std::string p = (dir / "a.truth.json").string();
  writeGroundTruth(p, t);
  const GroundTruth r = readGroundTruth(p);
  EXPECT_EQ(r.noise_sigma_mm, 0.12);
  EXPECT_EQ(r.scan, "a.ply");
  EXPECT_EQ(r.min_size_mm, 8);
  // At the top level, and no existing key is lost.
  const auto doc = nlohmann::json::parse(dingdent::test::readTextFile(p));
  EXPECT_EQ(doc.at("noise_sigma_mm"), 0.12);
  for (const char* key : {"deformations", "operator", "viewpoint", "scan"}) EXPECT_TRUE(doc.contains(key)) << key;
  for (const char* key : {"type", "center", "radius_mm", "depth_mm", "profile", "minor_radius_mm", "orientation_deg", "normal"})
    EXPECT_TRUE(doc.at("deformations")[0].contains(key)) << key;
}

TEST(GroundTruthFile, OldFilesWithoutNoiseSigmaStillRead) {
  TempDir dir;
  const std::string p = (dir / "old.truth.json").string();
  // A truth file as written before noise_sigma_mm existed.
  writeTextFile(p, R"({"deformations": [{"center": [-52.0, 24.0, -2.5], "depth_mm": 2.5, "minor_radius_mm": 9.45,
      "normal": [0.0, 0.0, 1.0], "orientation_deg": 20.0, "profile": "hammer", "radius_mm": 10.5, "type": "dent"}],
    "operator": {"max_size_mm": 40.0, "min_size_mm": 10.0}, "scan": "casing_panel_14626.ply",
    "viewpoint": [40.0, -90.0, 480.0]})");
  const GroundTruth r = readGroundTruth(p);
  ASSERT_EQ(r.deformations.size(), 1u);
  EXPECT_EQ(r.noise_sigma_mm, 0.0);
  EXPECT_EQ(r.max_size_mm, 40.0);
  // Unknown noise: depth alone excludes nothing, so the 21 mm dent is in scope.
  EXPECT_TRUE(inTargetScope(r.deformations[0], r));
  // null is unknown too; a negative or non-number sigma is an error.
  writeTextFile(p, R"({"deformations": [], "noise_sigma_mm": null})");
  EXPECT_EQ(readGroundTruth(p).noise_sigma_mm, 0.0);
  writeTextFile(p, R"({"deformations": [], "noise_sigma_mm": -0.1})");
  EXPECT_NE(problemOf([&] { readGroundTruth(p); }).find("noise_sigma_mm"), std::string::npos);
  writeTextFile(p, R"({"deformations": [], "noise_sigma_mm": "0.1"})");
  EXPECT_NE(problemOf([&] { readGroundTruth(p); }).find("noise_sigma_mm"), std::string::npos);
}

TEST(GroundTruthFile, BadFilesAreInputErrors) {
  TempDir dir;
  const std::string p = (dir / "t.json").string();
  EXPECT_NE(problemOf([&] { readGroundTruth((dir / "missing.json").string()); }).find("does not exist"), std::string::npos);
  writeTextFile(p, "");
  EXPECT_NE(problemOf([&] { readGroundTruth(p); }).find("empty"), std::string::npos);
  writeTextFile(p, "{\"deformations\": [");
  EXPECT_NE(problemOf([&] { readGroundTruth(p); }).find("not valid JSON"), std::string::npos);
  writeTextFile(p, "{\"operator\": {}}");
  EXPECT_NE(problemOf([&] { readGroundTruth(p); }).find("deformations"), std::string::npos);
  writeTextFile(p, R"({"deformations": [{"type": "bump", "center": [0,0,0], "radius_mm": 1, "depth_mm": 1}]})");
  EXPECT_NE(problemOf([&] { readGroundTruth(p); }).find("neither ding nor dent"), std::string::npos);
  writeTextFile(p, R"({"deformations": [{"type": "ding", "center": [0,0], "radius_mm": 1, "depth_mm": 1}]})");
  EXPECT_NE(problemOf([&] { readGroundTruth(p); }).find("3 numbers"), std::string::npos);
  writeTextFile(p, R"({"deformations": [{"type": "ding", "center": [0,0,0], "depth_mm": 1}]})");
  EXPECT_NE(problemOf([&] { readGroundTruth(p); }).find("radius_mm"), std::string::npos);
  // A clean panel is valid.
  writeTextFile(p, R"({"deformations": []})");
  EXPECT_TRUE(readGroundTruth(p).deformations.empty());
}

TEST(DetectionReportFile, ReadsTheContract) {
  TempDir dir;
  const std::string p = (dir / "report.json").string();
  writeTextFile(p, R"({"schema": "dingdent.report/1", "input": "scan.ply", "units": "mm",
    "deformations": [{"id": 4, "type": "dent", "certainty": 0.8, "centroid": [1, 2, 3], "normal": [0, 0, 1],
                      "area_mm2": 300, "depth_mm": 2.1, "width_mm": 20, "height_mm": 18,
                      "bbox": {"min": [0, 0, 0], "max": [2, 4, 6]}}],
    "rejected": [], "stages": []})");
  const DetectionReport r = readDetectionReport(p);
  EXPECT_EQ(r.input, "scan.ply");
  ASSERT_EQ(r.detections.size(), 1u);
  EXPECT_EQ(r.detections[0].id, 4);
  EXPECT_EQ(r.detections[0].type, "dent");
  EXPECT_DOUBLE_EQ(r.detections[0].certainty, 0.8);
  EXPECT_EQ(r.detections[0].centroid, Eigen::Vector3d(1, 2, 3));
  EXPECT_DOUBLE_EQ(r.detections[0].depth_mm, 2.1);
  writeTextFile(p, R"({"schema": "dingdent.report/1", "deformations": []})");
  EXPECT_TRUE(readDetectionReport(p).detections.empty());
}

TEST(DetectionReportFile, BadFilesAreInputErrors) {
  TempDir dir;
  const std::string p = (dir / "r.json").string();
  EXPECT_NE(problemOf([&] { readDetectionReport((dir / "none.json").string()); }).find("does not exist"), std::string::npos);
  EXPECT_NE(problemOf([&] { readDetectionReport(dir.path().string()); }).find("folder"), std::string::npos);
  writeTextFile(p, "  \n");
  EXPECT_NE(problemOf([&] { readDetectionReport(p); }).find("empty"), std::string::npos);
  writeTextFile(p, "[1, 2]");
  EXPECT_NE(problemOf([&] { readDetectionReport(p); }).find("not a JSON object"), std::string::npos);
  writeTextFile(p, R"({"schema": "other/2", "deformations": []})");
  EXPECT_NE(problemOf([&] { readDetectionReport(p); }).find("not a dingdent report"), std::string::npos);
  writeTextFile(p, R"({"schema": "dingdent.report/1"})");
  EXPECT_NE(problemOf([&] { readDetectionReport(p); }).find("deformations"), std::string::npos);
  writeTextFile(p, R"({"deformations": [{"type": "dent"}]})");
  EXPECT_NE(problemOf([&] { readDetectionReport(p); }).find("centroid"), std::string::npos);
  writeTextFile(p, R"({"units": "m", "deformations": []})");
  EXPECT_NE(problemOf([&] { readDetectionReport(p); }).find("units"), std::string::npos);
}
