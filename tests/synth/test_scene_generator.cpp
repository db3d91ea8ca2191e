#include <gtest/gtest.h>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "dingdent/common/error.h"
#include "dingdent/synth/scene_generator.h"
#include "dingdent/io/scan_reader.h"
#include "dingdent/synth/scene_spec_loader.h"
#include "test_support.h"

using namespace dingdent::synth;

namespace {

SceneSpec noisyScan(std::uint64_t seed) {
  SceneSpec s;
  s.name = "t";
  s.seed = seed;
  s.outline.size_mm = {200, 150};
  Deformation d;
  d.position = {20, -10};
  d.diameter_mm = 20;
  d.depth_mm = 2.5;
  s.deformations = {d};
  s.scanner.viewpoint = {50, -30, 500};
  s.scanner.spacing_mm = 2.0;
  s.scanner.noise_sigma_mm = 0.1;
  s.scanner.holes = 3;
  s.scanner.outliers = 5;
  s.scanner.border_roughness_mm = 2;
  s.scanner.border_band_mm = 3;
  s.scanner.border_sigma_mm = 0.3;
  s.scanner.mixed_pixel_fraction = 0.2;
  s.scanner.density_patches = 2;
  return s;
}

bool sameClouds(const dingdent::Cloud& a, const dingdent::Cloud& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i].x != b[i].x || a[i].y != b[i].y || a[i].z != b[i].z) return false;
  return true;
}

}  // namespace

TEST(SceneGenerator, SameSeedSameScanDifferentSeedDifferentScan) {
  SceneGenerator g;
  g.setSpec(noisyScan(17));
  const GeneratedScene a = g.generate(), b = g.generate();
  ASSERT_GT(a.cloud->size(), 1000u);
  EXPECT_TRUE(sameClouds(*a.cloud, *b.cloud));
  g.setSpec(noisyScan(18));
  const GeneratedScene c = g.generate();
  EXPECT_FALSE(sameClouds(*a.cloud, *c.cloud));
}

TEST(SceneGenerator, WrittenFilesAreIdenticalForTheSameSeed) {
  dingdent::test::TempDir d1, d2, d3;
  SceneGenerator g;
  g.setSpec(noisyScan(17));
  const auto files = g.write(g.generate(), d1.path().string());
  g.write(g.generate(), d2.path().string());
  ASSERT_EQ(files.size(), 2u);
  EXPECT_EQ(files[0], "t.ply");
  EXPECT_EQ(files[1], "t.truth.json");
  for (const auto& f : files) EXPECT_EQ(dingdent::test::readTextFile(d1 / f), dingdent::test::readTextFile(d2 / f)) << f;
  g.setSpec(noisyScan(19));
  g.write(g.generate(), d3.path().string());
  EXPECT_NE(dingdent::test::readTextFile(d1 / "t.ply"), dingdent::test::readTextFile(d3 / "t.ply"));
}

TEST(SceneGenerator, TruthCarriesTheScannerNoiseAndRoundTrips) {
  dingdent::test::TempDir dir;
  SceneGenerator g;
  SceneSpec spec = noisyScan(17);
  spec.scanner.noise_sigma_mm = 0.12;
  g.setSpec(spec);
  const GeneratedScene scene = g.generate();
  EXPECT_EQ(scene.truth.noise_sigma_mm, 0.12);
  g.write(scene, dir.path().string());
  const auto read = dingdent::evaluation::readGroundTruth((dir / "t.truth.json").string());
  EXPECT_EQ(read.noise_sigma_mm, 0.12);
  EXPECT_EQ(read.min_size_mm, spec.min_size_mm);
  ASSERT_EQ(read.deformations.size(), 1u);
  EXPECT_EQ(read.deformations[0].depth_mm, 2.5);
  // Exact sampling has no scanner noise, whatever the scanner block says.
  spec.sampling = Sampling::Exact;
  g.setSpec(spec);
  EXPECT_EQ(g.generate().truth.noise_sigma_mm, 0.0);
}

TEST(SceneGenerator, TruthCentreIsAVertexOfTheNoiselessSampleAndStandsDepthOffThePanel) {
  // Exact sampling on a 1 mm grid with the deformation on a grid node: the truth centre is
  // a generated vertex; the same spec without the deformation gives the undeformed vertex,
  // depth away along the normal.
  for (const char* shape : {"flat", "cylinder", "sphere", "saddle"}) {
    for (const char* type : {"ding", "dent"}) {
      const std::string yaml = std::string("name: x\nsampling: exact\nexact: {spacing_mm: 1.0}\n") +
                               "panel: {shape: " + shape + ", radius_mm: 600, radii_mm: [700, 900], size_mm: [200, 160]}\n" +
                               "deformations: [{type: " + type + ", position: [40, -30], diameter_mm: 24, depth_mm: 1.5}]\n";
      SCOPED_TRACE(std::string(shape) + " " + type);
      SceneSpec spec = parseSceneSpecs(yaml, "test").front();
      SceneGenerator g;
      g.setSpec(spec);
      const GeneratedScene deformed = g.generate();
      ASSERT_EQ(deformed.truth.deformations.size(), 1u);
      const auto& t = deformed.truth.deformations[0];
      EXPECT_EQ(t.type, type);
      EXPECT_DOUBLE_EQ(t.radius_mm, 12.0);
      EXPECT_DOUBLE_EQ(t.depth_mm, 1.5);
      double best = 1e9;
      std::size_t at = 0;
      for (std::size_t i = 0; i < deformed.cloud->size(); ++i) {
        const auto& p = (*deformed.cloud)[i];
        const double dist = (Eigen::Vector3d(p.x, p.y, p.z) - t.center).norm();
        if (dist < best) {
          best = dist;
          at = i;
        }
      }
      EXPECT_LT(best, 1e-4);  // the centre lies on the generated surface

      spec.deformations.clear();
      g.setSpec(spec);
      const GeneratedScene plain = g.generate();
      ASSERT_EQ(plain.cloud->size(), deformed.cloud->size());
      const auto& q = (*plain.cloud)[at];
      const Eigen::Vector3d undeformed(q.x, q.y, q.z);
      // Depth along the normal: the vertical offset projected on the normal.
      const double along = (t.center - undeformed).dot(t.normal);
      EXPECT_NEAR(along, std::string(type) == "ding" ? 1.5 : -1.5, 1e-3);
      // Far from the deformation nothing moved.
      const auto& far_d = (*deformed.cloud)[0];
      const auto& far_p = (*plain.cloud)[0];
      EXPECT_EQ(far_d.z, far_p.z);
    }
  }
}

TEST(SceneGenerator, PoseMovesPointsTruthAndViewpointTogether) {
  SceneSpec s = noisyScan(3);
  s.scanner.noise_sigma_mm = 0;
  s.scanner.outliers = 0;
  SceneGenerator g;
  g.setSpec(s);
  const GeneratedScene base = g.generate();
  s.rotate_deg = {10, -20, 30};
  s.translate_mm = {100, 200, 300};
  g.setSpec(s);
  const GeneratedScene moved = g.generate();
  const Eigen::Isometry3d pose = s.pose();
  EXPECT_LT((moved.viewpoint - pose * base.viewpoint).norm(), 1e-9);
  EXPECT_LT((moved.truth.deformations[0].center - pose * base.truth.deformations[0].center).norm(), 1e-9);
  ASSERT_EQ(moved.cloud->size(), base.cloud->size());
  const auto& a = (*base.cloud)[100];
  const auto& b = (*moved.cloud)[100];
  EXPECT_LT(((pose * Eigen::Vector3d(a.x, a.y, a.z)) - Eigen::Vector3d(b.x, b.y, b.z)).norm(), 1e-3);
  ASSERT_TRUE(moved.truth.viewpoint.has_value());
  EXPECT_LT((*moved.truth.viewpoint - moved.viewpoint).norm(), 1e-9);
}

TEST(SceneGenerator, SmoothingMakesAMesh) {
  SceneSpec s = noisyScan(3);
  s.smoothing.iterations = 3;
  SceneGenerator g;
  g.setSpec(s);
  const GeneratedScene scene = g.generate();
  ASSERT_TRUE(scene.mesh);
  EXPECT_GT(scene.mesh->triangleCount(), scene.mesh->vertexCount());
  EXPECT_EQ(scene.cloud->size(), scene.mesh->vertexCount());
}

TEST(SceneGenerator, ImpossibleSpecIsAnInputErrorNamingTheScan) {
  SceneSpec s = noisyScan(3);
  s.deformations[0].position = {500, 0};
  SceneGenerator g;
  g.setSpec(s);
  try {
    g.generate();
    FAIL() << "expected an InputError";
  } catch (const dingdent::InputError& e) {
    EXPECT_EQ(e.where(), "t");
  }
}

TEST(SceneGenerator, EveryOutputFormatReadsBack) {
  dingdent::test::TempDir dir;
  for (const char* format : {"ply", "pcd", "xyz", "obj", "stl"}) {
    SCOPED_TRACE(format);
    SceneSpec s = noisyScan(4);
    s.name = std::string("scan_") + format;
    s.output.format = format;
    s.output.mesh = std::string(format) == "obj" || std::string(format) == "stl";
    // io::writeCloud carries the sensor origin into the PCD VIEWPOINT line only on its
    // with-normals path at present, so the PCD case writes normals.
    s.output.normals = std::string(format) == "pcd";
    SceneGenerator g;
    g.setSpec(s);
    const GeneratedScene scene = g.generate();
    const auto files = g.write(scene, dir.path().string());
    const auto read = dingdent::io::readScan((dir / files[0]).string());
    if (std::string(format) == "stl") {
      EXPECT_GT(read.cloud->size(), 0u);  // STL repeats or merges vertices; the faces are what count
    } else {
      EXPECT_EQ(read.cloud->size(), scene.cloud->size());
    }
    EXPECT_EQ(static_cast<bool>(read.mesh), s.output.mesh);
    if (read.mesh) {
      EXPECT_EQ(read.mesh->triangleCount(), scene.mesh->triangleCount());
    }
    if (std::string(format) == "pcd") {
      ASSERT_TRUE(read.viewpoint.has_value());
      EXPECT_NEAR((read.viewpoint->cast<double>() - scene.viewpoint).norm(), 0.0, 1e-3);
    }
  }
}

TEST(SceneGenerator, CommittedChapterScansAreWhatTheirSpecsMake) {
  // scans/chapter holds generated files; they must match scans/chapter.yaml (regenerate with
  // scans/generate.sh after changing the generator).
  const auto dir = dingdent::test::sourceDir() / "scans";
  const auto specs = loadSceneSpecs((dir / "chapter.yaml").string());
  std::size_t checked = 0;
  for (const SceneSpec& spec : specs) {
    const auto scan_path = dir / "chapter" / (spec.name + "." + spec.output.format);
    if (!std::filesystem::exists(scan_path)) continue;  // generated, not committed
    SCOPED_TRACE(spec.name);
    SceneGenerator g;
    g.setSpec(spec);
    const GeneratedScene scene = g.generate();
    const auto read = dingdent::io::readScan(scan_path.string());
    ASSERT_EQ(read.cloud->size(), scene.cloud->size());
    double worst = 0.0;
    for (std::size_t i = 0; i < scene.cloud->size(); ++i) {
      const auto& a = (*scene.cloud)[i];
      const auto& b = (*read.cloud)[i];
      worst = std::max({worst, static_cast<double>(std::abs(a.x - b.x)), static_cast<double>(std::abs(a.y - b.y)),
                        static_cast<double>(std::abs(a.z - b.z))});
    }
    EXPECT_LT(worst, 1e-4);
    const auto truth = dingdent::evaluation::readGroundTruth((dir / "chapter" / (spec.name + ".truth.json")).string());
    ASSERT_EQ(truth.deformations.size(), scene.truth.deformations.size());
    for (std::size_t k = 0; k < truth.deformations.size(); ++k)
      EXPECT_LT((truth.deformations[k].center - scene.truth.deformations[k].center).norm(), 1e-3);
    EXPECT_EQ(truth.noise_sigma_mm, scene.truth.noise_sigma_mm);
    EXPECT_NE(dingdent::test::readTextFile(dir / "chapter" / (spec.name + ".truth.json")).find("\"noise_sigma_mm\""),
              std::string::npos)
        << "regenerate with scans/generate.sh";
    ++checked;
  }
  EXPECT_GE(checked, 7u);
}
