// Defects pushed into a real scan (real_scan_injection.h): ../shared/data's stereo scan of a
// table (skipped, visibly, when it is absent) and a small synthetic organised PCD built here.
#include <gtest/gtest.h>

#include <pcl/io/pcd_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>

#include "dingdent/common/error.h"
#include "dingdent/io/scan_reader.h"
#include "dingdent/synth/npz_model.h"
#include "dingdent/synth/random.h"
#include "dingdent/synth/real_scan_injection.h"
#include "test_support.h"

using namespace dingdent::synth;

namespace {

constexpr const char* kMug = "table_scene_mug_stereo_textured.pcd";

#define REQUIRE_MUG_SCAN()                                                                                      \
  do {                                                                                                          \
    if (!std::filesystem::exists(resolveDataFile(kMug)))                                                        \
      GTEST_SKIP() << "skipped: " << resolveDataFile(kMug).string()                                             \
                   << " is not present (../shared/data beside the checkout, or $DINGDENT_DATA_DIR)";            \
  } while (0)

// The file's points as the injection reads them: float(double(file value) x scale).
std::vector<Eigen::Vector3f> filePoints(const std::string& path, double scale, std::uint32_t* width = nullptr,
                                        std::uint32_t* height = nullptr) {
  pcl::PointCloud<pcl::PointXYZ> c;
  EXPECT_EQ(pcl::io::loadPCDFile(path, c), 0);
  if (width) *width = c.width;
  if (height) *height = c.height;
  std::vector<Eigen::Vector3f> out;
  for (const auto& p : c)
    out.emplace_back(static_cast<float>(static_cast<double>(p.x) * scale), static_cast<float>(static_cast<double>(p.y) * scale),
                     static_cast<float>(static_cast<double>(p.z) * scale));
  return out;
}

bool finite(const Eigen::Vector3f& p) { return std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.z()); }
bool sameBits(const Eigen::Vector3f& a, const Eigen::Vector3f& b) { return std::memcmp(a.data(), b.data(), sizeof(float) * 3) == 0; }
std::size_t nanCount(const std::vector<Eigen::Vector3f>& pts) {
  std::size_t n = 0;
  for (const auto& p : pts) n += !finite(p);
  return n;
}

// In-plane distance of p from the truth centre's normal line.
double inPlaneDistance(const Eigen::Vector3f& p, const dingdent::evaluation::TruthDeformation& t) {
  const Eigen::Vector3d d = p.cast<double>() - t.center;
  return (d - t.normal * d.dot(t.normal)).norm();
}

// Every truth centre on the displaced data: a point within 1 mm, and the points near it moved
// by about the depth, outward for a ding.
void expectCentresOnTheDisplacedData(const InjectedScan& scan, const std::vector<Eigen::Vector3f>& original) {
  ASSERT_FALSE(scan.truth.deformations.empty());
  for (const auto& t : scan.truth.deformations) {
    double nearest = std::numeric_limits<double>::infinity(), moved = 0.0;
    int near = 0;
    for (std::size_t i = 0; i < scan.points.size(); ++i) {
      if (!finite(scan.points[i])) continue;
      nearest = std::min(nearest, (scan.points[i].cast<double>() - t.center).norm());
      if (scan.displaced[i] && inPlaneDistance(scan.points[i], t) < 1.5) {
        moved += (scan.points[i] - original[scan.source_index[i]]).cast<double>().dot(t.normal);
        ++near;
      }
    }
    EXPECT_LT(nearest, 1.0) << t.type << " at " << t.center.transpose();
    ASSERT_GT(near, 0);
    const double sign = t.type == "ding" ? 1.0 : -1.0;
    EXPECT_NEAR(moved / near, sign * t.depth_mm, 0.1 * t.depth_mm) << t.type << " " << t.profile;
    EXPECT_GT(t.normal.dot(*scan.truth.viewpoint - t.center), 0.0) << "the normal points toward the sensor";
  }
}

// Points farther than the radius from every truth centre (in-plane) are the file's, bit for bit.
void expectUntouchedOutsideTheFootprints(const InjectedScan& scan, const std::vector<Eigen::Vector3f>& original) {
  std::size_t outside = 0;
  for (std::size_t i = 0; i < scan.points.size(); ++i) {
    const Eigen::Vector3f& o = original[scan.source_index[i]];
    bool in = false;
    for (const auto& t : scan.truth.deformations) in = in || (finite(o) && inPlaneDistance(o, t) < t.radius_mm + 0.01);
    if (in) continue;
    ++outside;
    if (!finite(o)) {
      EXPECT_FALSE(finite(scan.points[i])) << i;
    } else {
      EXPECT_TRUE(sameBits(scan.points[i], o)) << "point " << i << " moved";
    }
    EXPECT_FALSE(scan.displaced[i]) << i;
  }
  EXPECT_GT(outside, scan.points.size() / 2);
}

void expectSameScan(const InjectedScan& a, const InjectedScan& b) {
  ASSERT_EQ(a.points.size(), b.points.size());
  for (std::size_t i = 0; i < a.points.size(); ++i) ASSERT_TRUE(sameBits(a.points[i], b.points[i])) << i;
  ASSERT_EQ(a.truth.deformations.size(), b.truth.deformations.size());
  for (std::size_t k = 0; k < a.truth.deformations.size(); ++k) {
    EXPECT_EQ(a.truth.deformations[k].center, b.truth.deformations[k].center);
    EXPECT_EQ(a.truth.deformations[k].depth_mm, b.truth.deformations[k].depth_mm);
    EXPECT_EQ(a.truth.deformations[k].type, b.truth.deformations[k].type);
  }
  EXPECT_EQ(a.pixel_noise_mm, b.pixel_noise_mm);
}

// Reads `path` with the project's reader and checks it holds scan's finite points (in mm).
void expectReaderReads(const InjectedScan& scan, const std::string& path, double unit_scale, bool organised) {
  dingdent::io::ScanReadOptions options;
  options.unit_scale = unit_scale;
  const dingdent::io::Scan read = dingdent::io::readScan(path, options);
  EXPECT_EQ(read.format, "pcd");
  EXPECT_EQ(read.organized, organised);
  EXPECT_EQ(read.source_width, scan.width);
  EXPECT_EQ(read.source_height, scan.height);
  EXPECT_EQ(read.dropped_nonfinite, nanCount(scan.points));
  ASSERT_EQ(read.cloud->size(), scan.points.size() - nanCount(scan.points));
  ASSERT_TRUE(read.viewpoint.has_value());
  EXPECT_LT((read.viewpoint->cast<double>() - scan.viewpoint).norm(), 1e-3);
  std::size_t k = 0;
  double worst = 0.0;
  for (const auto& p : scan.points) {
    if (!finite(p)) continue;
    worst = std::max(worst, static_cast<double>((read.cloud->points[k++].getVector3fMap() - p).norm()));
  }
  EXPECT_LT(worst, 1e-3) << path;
  EXPECT_NE(dingdent::test::readTextFile(path).find("DATA binary_compressed"), std::string::npos);
}

RealScanInjection mugOptions(int count = 3) {
  RealScanInjection o;
  o.file = kMug;
  o.count = count;
  return o;
}

// A 160 x 120 organised scan in metres, 1 mm pixels, 1 m from a sensor at the origin: a tilted
// plane with 0.2 mm noise, a NaN hole (radius 15 mm around (-40, 20) mm) and a box standing on
// it (x > 55 mm, y > 35 mm, 30 mm up toward the sensor).
void writeSyntheticScan(const std::filesystem::path& path) {
  pcl::PointCloud<pcl::PointXYZ> c(160, 120);
  Random rng(42);
  for (int j = 0; j < 120; ++j)
    for (int i = 0; i < 160; ++i) {
      const double x = (i - 80) * 1e-3, y = (j - 60) * 1e-3;
      double z = 1.0 + 0.05 * x + rng.normal(0.0, 0.2e-3);
      if (x > 0.055 && y > 0.035) z -= 0.030;
      pcl::PointXYZ& p = c.at(i, j);
      if (std::hypot(x + 0.040, y - 0.020) < 0.015) {
        p.x = p.y = p.z = std::numeric_limits<float>::quiet_NaN();
      } else {
        p = pcl::PointXYZ(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z));
      }
    }
  c.is_dense = false;
  ASSERT_EQ(pcl::io::savePCDFileBinaryCompressed(path.string(), c), 0);
}

}  // namespace

TEST(RealScanInjection, SyntheticOrganisedScanWithAHoleAndABox) {
  dingdent::test::TempDir dir;
  const std::filesystem::path file = dir / "plane.pcd";
  writeSyntheticScan(file);
  RealScanInjection o;
  o.file = file.string();  // absolute: resolveDataFile leaves it
  o.count = 2;
  o.diameter_min_mm = 20;
  o.diameter_max_mm = 30;
  o.margin_mm = 5;
  o.min_gap_mm = 5;
  const InjectedScan scan = injectIntoRealScan(o, 3);
  const std::vector<Eigen::Vector3f> original = filePoints(file.string(), 1000.0);

  EXPECT_EQ(scan.source, file.string());
  EXPECT_EQ(scan.width, 160u);
  EXPECT_EQ(scan.height, 120u);
  EXPECT_EQ(nanCount(scan.points), nanCount(original));
  EXPECT_GT(nanCount(original), 600u);
  EXPECT_NEAR(scan.pixel_noise_mm, 0.2, 0.03);
  EXPECT_NEAR(scan.ripple_rms_mm, 0.2, 0.03);
  EXPECT_LT(scan.plane_normal.z(), -0.99) << "toward the sensor at the origin";
  EXPECT_EQ(scan.truth.noise_sigma_mm, scan.pixel_noise_mm);
  EXPECT_DOUBLE_EQ(scan.truth.min_size_mm, 16.0);
  EXPECT_DOUBLE_EQ(scan.truth.max_size_mm, 36.0);
  ASSERT_EQ(scan.truth.deformations.size(), 2u);
  for (const auto& t : scan.truth.deformations) {
    EXPECT_GE(2 * t.radius_mm, 20.0);
    EXPECT_LE(2 * t.radius_mm, 30.0);
    EXPECT_GT(std::hypot(t.center.x() + 40.0, t.center.y() - 20.0), t.radius_mm + 15.0) << "clear of the hole";
  }
  expectCentresOnTheDisplacedData(scan, original);
  expectUntouchedOutsideTheFootprints(scan, original);
  for (std::size_t i = 0; i < scan.points.size(); ++i)
    if (finite(original[i]) && original[i].x() > 55.0 && original[i].y() > 35.0) {
      EXPECT_FALSE(scan.displaced[i]) << "the box moved";
    }

  expectSameScan(scan, injectIntoRealScan(o, 3));
  writeInjectedScan(scan, (dir / "out_m.pcd").string(), true);
  expectReaderReads(scan, (dir / "out_m.pcd").string(), 1000.0, true);

  o.file = (dir / "missing.pcd").string();
  try {
    injectIntoRealScan(o, 3);
    ADD_FAILURE() << "no error for a missing file";
  } catch (const dingdent::InputError& e) {
    EXPECT_EQ(e.where(), o.file);
  }
}

TEST(RealScanInjection, MugScanIsDeterministicForASeed) {
  REQUIRE_MUG_SCAN();
  const InjectedScan a = injectIntoRealScan(mugOptions(), 11);
  expectSameScan(a, injectIntoRealScan(mugOptions(), 11));
  const InjectedScan c = injectIntoRealScan(mugOptions(), 12);
  EXPECT_NE(a.truth.deformations[0].center, c.truth.deformations[0].center);
}

TEST(RealScanInjection, MugScanTablePlaneNoise) {
  REQUIRE_MUG_SCAN();
  const InjectedScan scan = injectIntoRealScan(mugOptions(), 1);
  std::cout << "table plane: " << scan.plane_inliers << " inliers, pixel noise " << scan.pixel_noise_mm
            << " mm, ripple RMS " << scan.ripple_rms_mm << " mm, normal " << scan.plane_normal.transpose() << "\n";
  EXPECT_GT(scan.plane_inliers, 100000u);
  EXPECT_GT(scan.pixel_noise_mm, 0.15);
  EXPECT_LT(scan.pixel_noise_mm, 0.4);
  EXPECT_GT(scan.ripple_rms_mm, scan.pixel_noise_mm) << "the real ripple adds to the pixel noise";
  EXPECT_LT(scan.ripple_rms_mm, 2.5);
  EXPECT_EQ(scan.truth.noise_sigma_mm, scan.pixel_noise_mm);
  EXPECT_DOUBLE_EQ(scan.truth.min_size_mm, 24.0);
  EXPECT_DOUBLE_EQ(scan.truth.max_size_mm, 84.0);
  ASSERT_TRUE(scan.truth.viewpoint.has_value());
  EXPECT_EQ(*scan.truth.viewpoint, Eigen::Vector3d::Zero()) << "the file's sensor origin";
}

TEST(RealScanInjection, MugScanTruthCentresLieOnTheDisplacedData) {
  REQUIRE_MUG_SCAN();
  const std::vector<Eigen::Vector3f> original = filePoints(resolveDataFile(kMug).string(), 1000.0);
  for (std::uint64_t seed : {1u, 2u}) {
    const InjectedScan scan = injectIntoRealScan(mugOptions(5), seed);
    ASSERT_EQ(scan.truth.deformations.size(), 5u);
    expectCentresOnTheDisplacedData(scan, original);
  }
}

TEST(RealScanInjection, MugScanOutsideTheFootprintsIsTheFileBitForBit) {
  REQUIRE_MUG_SCAN();
  std::uint32_t w = 0, h = 0;
  const std::vector<Eigen::Vector3f> original = filePoints(resolveDataFile(kMug).string(), 1000.0, &w, &h);
  const InjectedScan scan = injectIntoRealScan(mugOptions(5), 4);
  EXPECT_EQ(scan.width, 640u);
  EXPECT_EQ(scan.height, 480u);
  EXPECT_EQ(w, 640u);
  EXPECT_EQ(h, 480u);
  ASSERT_EQ(scan.points.size(), 640u * 480u);
  EXPECT_EQ(nanCount(scan.points), nanCount(original));
  expectUntouchedOutsideTheFootprints(scan, original);

  RealScanInjection flat = mugOptions(5);
  flat.organised = false;
  const InjectedScan loose = injectIntoRealScan(flat, 4);
  EXPECT_EQ(loose.height, 1u);
  EXPECT_EQ(loose.points.size(), original.size() - nanCount(original));
  EXPECT_EQ(nanCount(loose.points), 0u);
  for (std::size_t k = 0; k < loose.points.size(); ++k)
    ASSERT_TRUE(sameBits(loose.points[k], scan.points[loose.source_index[k]])) << k;
  expectUntouchedOutsideTheFootprints(loose, original);
}

TEST(RealScanInjection, MugScanRoundTripsThroughTheReader) {
  REQUIRE_MUG_SCAN();
  dingdent::test::TempDir dir;
  const InjectedScan scan = injectIntoRealScan(mugOptions(), 5);
  writeInjectedScan(scan, (dir / "mm.pcd").string(), false);
  expectReaderReads(scan, (dir / "mm.pcd").string(), 1.0, true);
  writeInjectedScan(scan, (dir / "m.pcd").string(), true);
  expectReaderReads(scan, (dir / "m.pcd").string(), 1000.0, true);

  RealScanInjection flat = mugOptions();
  flat.organised = false;
  const InjectedScan loose = injectIntoRealScan(flat, 5);
  writeInjectedScan(loose, (dir / "loose.pcd").string(), true);
  expectReaderReads(loose, (dir / "loose.pcd").string(), 1000.0, false);
}

TEST(RealScanInjection, MugScanImpossibleRequestNamesTheFile) {
  REQUIRE_MUG_SCAN();
  RealScanInjection o = mugOptions(50);
  o.diameter_min_mm = o.diameter_max_mm = 70;
  try {
    injectIntoRealScan(o, 1);
    ADD_FAILURE() << "50 defects of 70 mm were placed";
  } catch (const dingdent::InputError& e) {
    EXPECT_EQ(e.where(), resolveDataFile(kMug).string());
    EXPECT_NE(std::string(e.what()).find(kMug), std::string::npos) << e.what();
    EXPECT_NE(e.problem().find("cannot place 50 defects"), std::string::npos) << e.what();
  }
}
