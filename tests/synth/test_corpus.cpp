// The corpus drawn from distributions (scans/corpus.yaml form; tests/synth/smoke_corpus.yaml):
// deterministic per scene, split by scene number, the drawn values inside their ranges, and
// each truth where its defect is. Not a detection figure.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>
#include <set>

#include "dingdent/common/error.h"
#include "dingdent/evaluation/ground_truth.h"
#include "dingdent/synth/corpus_redraw.h"
#include "dingdent/synth/npz_model.h"
#include "dingdent/synth/scene_generator.h"
#include "dingdent/synth/scene_spec_loader.h"
#include "test_support.h"

namespace fs = std::filesystem;
using dingdent::synth::SceneEntry;

namespace {

std::string smokeSpec() { return dingdent::test::readTextFile(dingdent::test::sourceDir() / "tests/synth/smoke_corpus.yaml"); }

std::vector<SceneEntry> drawSmoke(const std::vector<std::string>& splits = {}) {
  return dingdent::synth::parseSceneEntries(smokeSpec(), "smoke_corpus.yaml", splits);
}

int sceneNumber(const std::string& name) { return std::stoi(name.substr(1)); }

double nearestDistance(const dingdent::Cloud& cloud, const Eigen::Vector3d& p) {
  double best = 1e300;
  for (const auto& q : cloud.points) best = std::min(best, (q.getVector3fMap().cast<double>() - p).norm());
  return best;
}

}  // namespace

TEST(Corpus, SameSpecSameScenesAndEachSceneIndependentOfTheOthers) {
  const auto all = drawSmoke();
  const auto again = drawSmoke();
  ASSERT_EQ(all.size(), again.size());
  for (std::size_t i = 0; i < all.size(); ++i) EXPECT_EQ(all[i].yaml, again[i].yaml) << all[i].name;
  // One split alone draws exactly the same scenes as they were in the whole corpus.
  const auto test = drawSmoke({"test"});
  ASSERT_FALSE(test.empty());
  std::map<std::string, std::string> by_name;
  for (const auto& e : all) by_name[e.name] = e.yaml;
  for (const auto& e : test) EXPECT_EQ(e.yaml, by_name.at(e.name)) << e.name;
  // More scenes leave the first ones as they were.
  std::string bigger = smokeSpec();
  bigger.replace(bigger.find("scenes: 30"), 10, "scenes: 34");
  bigger.replace(bigger.find("sealed: [26, 30]"), 16, "sealed: [26, 34]");
  const auto more = dingdent::synth::parseSceneEntries(bigger, "bigger", {});
  EXPECT_GT(more.size(), all.size());
  for (const auto& e : more)
    if (by_name.count(e.name)) EXPECT_EQ(e.yaml, by_name.at(e.name)) << e.name;
}

TEST(Corpus, SplitFollowsTheSceneNumber) {
  const auto all = drawSmoke();
  std::set<std::string> splits;
  for (const auto& e : all) {
    const int k = sceneNumber(e.name);
    const std::string expected = k <= 15 ? "train" : k <= 25 ? "test" : "sealed";
    EXPECT_EQ(e.split, expected) << e.name;
    EXPECT_EQ(dingdent::synth::realiseScene(e).split, expected) << e.name;
    splits.insert(e.split);
  }
  EXPECT_EQ(splits.size(), 3u);
  for (const auto& e : drawSmoke({"train"})) EXPECT_EQ(e.split, "train");
}

TEST(Corpus, DrawnValuesStayInTheirRanges) {
  const auto all = drawSmoke();
  // Without ../shared/data the car-model and real-scan scenes are left out (about half).
  const bool have_data = fs::exists(dingdent::synth::resolveDataFile("ferrari_parts.npz")) &&
                         fs::exists(dingdent::synth::resolveDataFile("table_scene_mug_stereo_textured.pcd"));
  if (!have_data) std::cout << "note: ../shared/data is absent: only the parametric scenes are checked\n";
  ASSERT_GE(all.size(), have_data ? 30u : 12u);
  int clean = 0, with_defects = 0, out_of_range = 0, in_range = 0;
  std::set<std::string> profiles, formats;
  for (const auto& e : all) {
    const auto s = dingdent::synth::realiseScene(e);
    ASSERT_FALSE(s.conditions.empty()) << e.name;
    EXPECT_FALSE(s.drawn_json.empty()) << e.name;
    if (s.real_scan) continue;
    EXPECT_GE(s.scanner.spacing_mm, 0.5 * 0.999) << e.name;
    EXPECT_GE(s.scanner.noise_sigma_mm, 0.01 * 0.99) << e.name;
    EXPECT_LE(s.scanner.noise_sigma_mm, 0.3 * 1.01) << e.name;
    EXPECT_GE(s.min_size_mm, 5.0);
    EXPECT_LE(s.min_size_mm, 15.0);
    EXPECT_GE(s.max_size_mm, 30.0);
    EXPECT_LE(s.max_size_mm, 60.0);
    EXPECT_LE(s.deformations.size(), 6u);
    // The points budget holds (40 000 here), up to what the crop's minimum size allows.
    const double points = s.outline.size_mm.x() * s.outline.size_mm.y() / (s.scanner.spacing_mm * s.scanner.spacing_mm);
    EXPECT_LE(points, 40000 * 1.01) << e.name;
    (s.deformations.empty() ? clean : with_defects)++;
    formats.insert(s.conditions.at("format"));
    for (const auto& d : s.deformations) {
      profiles.insert(d.conditions.at("profile"));
      const double dia = d.diameter_mm;
      (dia < s.min_size_mm || dia > s.max_size_mm ? out_of_range : in_range)++;
      EXPECT_GT(d.depth_mm, 0.0);
      EXPECT_LE(d.depth_mm, 0.12 * d.diameter_mm + 1e-3) << e.name;  // both rounded as written
    }
  }
  EXPECT_GT(clean, 0);
  EXPECT_GT(with_defects, clean);
  EXPECT_GT(in_range, out_of_range);
  EXPECT_GT(out_of_range, 0) << "sizes outside the operator's range must be in the corpus";
  EXPECT_GE(profiles.size(), 4u);
  EXPECT_GE(formats.size(), 3u);
}

TEST(Corpus, EveryTruthIsOnItsDefect) {
  int checked = 0;
  for (const auto& e : drawSmoke({"train"})) {
    const auto spec = dingdent::synth::realiseScene(e);
    if (spec.real_scan || spec.deformations.empty()) continue;
    dingdent::synth::SceneGenerator generator;
    generator.setSpec(spec);
    const auto scene = generator.generate();
    ASSERT_EQ(scene.truth.deformations.size(), spec.deformations.size()) << e.name;
    EXPECT_EQ(scene.truth.split, "train");
    EXPECT_EQ(scene.truth.conditions.at("spacing"), spec.conditions.at("spacing"));
    for (std::size_t i = 0; i < spec.deformations.size(); ++i) {
      // The surface moved by the full depth at the defect's centre, in the defect's direction...
      const double moved = scene.surface->deformationDisplacement(i, spec.deformations[i].position);
      const double sign = spec.deformations[i].type == dingdent::synth::DeformationType::Ding ? 1.0 : -1.0;
      EXPECT_NEAR(moved, sign * spec.deformations[i].depth_mm, 0.02 * spec.deformations[i].depth_mm + 1e-6) << e.name;
      // ...and the scan has points there (the truth is in the written frame, pose applied).
      EXPECT_LT(nearestDistance(*scene.cloud, scene.truth.deformations[i].center), 3.0 * spec.scanner.spacing_mm + 2.0)
          << e.name << " deformation " << i;
      EXPECT_FALSE(scene.truth.deformations[i].conditions.at("placement").empty());
    }
    ++checked;
  }
  EXPECT_GE(checked, 4);
}

TEST(Corpus, MalformedDistributionsNameTheKey) {
  EXPECT_THROW(
      {
        try {
          dingdent::synth::parseSceneEntries("distributions: {scenes: 5, spacing: [1, 2]}", "c.yaml", {});
        } catch (const dingdent::InputError& e) {
          EXPECT_NE(std::string(e.what()).find("distributions.spacing"), std::string::npos) << e.what();
          throw;
        }
      },
      dingdent::InputError);
  EXPECT_THROW(dingdent::synth::parseSceneEntries("distributions: {split: {train: [1, 10], test: [5, 20]}}", "c.yaml", {}),
               dingdent::InputError);
  EXPECT_THROW(dingdent::synth::parseSceneEntries("distributions: {clean_share: 1.5}", "c.yaml", {}), dingdent::InputError);
}

// ------------------------------------------------------------ what the corpus asks of the generator

namespace {
dingdent::synth::SceneSpec flatScene(const std::string& extra) {
  const auto specs = dingdent::synth::parseSceneSpecs(R"(
name: s
seed: 5
panel: {size_mm: [120, 80]}
deformations: [{type: dent, position: [10, 5], diameter_mm: 20, depth_mm: 0.8}]
scanner: {viewpoint: [0, 0, 500], spacing_mm: 2, noise_sigma_mm: 0.02}
)" + extra, "inline");
  return specs.at(0);
}

dingdent::synth::GeneratedScene generate(const dingdent::synth::SceneSpec& s) {
  dingdent::synth::SceneGenerator g;
  g.setSpec(s);
  return g.generate();
}
}  // namespace

TEST(CorpusGenerator, BackgroundAndSecondPassAddPointsButNoTruth) {
  const auto plain = generate(flatScene(""));
  const auto wall = generate(flatScene("background: {wall_mm: 150, neighbour: {side: '+x', gap_mm: 4, width_mm: 30}}\n"));
  EXPECT_GT(wall.background_points, 500u);
  EXPECT_EQ(wall.cloud->size(), plain.cloud->size() + wall.background_points);
  EXPECT_EQ(wall.truth.deformations.size(), 1u);
  // The wall lies 150 mm behind the panel: its points are far below the panel's.
  int behind = 0;
  for (const auto& q : wall.cloud->points) behind += q.z < -100.0f;
  EXPECT_GT(behind, 200);
  const auto two = generate(flatScene("passes: {count: 2, viewpoint_offset_mm: [100, 0, 0], misregistration_mm: 0.03}\n"));
  EXPECT_GT(two.cloud->size(), plain.cloud->size() * 3 / 2);
  EXPECT_THROW(flatScene("passes: {count: 2}\noutput: {format: ply, mesh: true}\n"), dingdent::InputError);
}

TEST(CorpusGenerator, OrganisedMetresAndShuffledOutputs) {
  dingdent::test::TempDir dir;
  const auto organised_spec = flatScene("output: {format: pcd, organised: true, units: m}\n");
  dingdent::synth::SceneGenerator g;
  g.setSpec(organised_spec);
  const auto scene = g.generate();
  g.write(scene, dir.path().string());
  pcl::PointCloud<pcl::PointXYZ> grid;
  ASSERT_EQ(pcl::io::loadPCDFile((dir / "s.pcd").string(), grid), 0);
  EXPECT_EQ(grid.width, static_cast<std::uint32_t>(scene.grid.width));
  EXPECT_EQ(grid.height, static_cast<std::uint32_t>(scene.grid.height));
  std::size_t finite = 0;
  double max_abs = 0.0;
  for (const auto& q : grid.points)
    if (std::isfinite(q.x)) ++finite, max_abs = std::max(max_abs, static_cast<double>(std::abs(q.x)));
  EXPECT_EQ(finite, scene.grid.validCount());
  EXPECT_LT(max_abs, 0.1) << "metres: a 120 mm panel is within 0.06 m of its centre";
  const auto truth = dingdent::evaluation::readGroundTruth((dir / "s.truth.json").string());
  EXPECT_EQ(truth.units, "m");
  EXPECT_GT(std::abs(truth.deformations.at(0).center.x()), 1.0) << "the truth stays in mm";
  EXPECT_FALSE(fs::exists(dir / ".tmp-s.pcd"));

  const auto in_order = generate(flatScene(""));
  const auto shuffled = generate(flatScene("output: {format: ply, shuffle: true}\n"));
  ASSERT_EQ(in_order.cloud->size(), shuffled.cloud->size());
  bool same_order = true;
  std::multiset<std::tuple<float, float, float>> a, b;
  for (std::size_t i = 0; i < in_order.cloud->size(); ++i) {
    const auto& p = in_order.cloud->points[i];
    const auto& q = shuffled.cloud->points[i];
    same_order = same_order && p.x == q.x && p.y == q.y;
    a.insert({p.x, p.y, p.z});
    b.insert({q.x, q.y, q.z});
  }
  EXPECT_FALSE(same_order);
  EXPECT_EQ(a, b) << "shuffling keeps every point";
}

TEST(CorpusGenerator, NewProfilesAndWaviness) {
  const auto creased = flatScene("").deformations.at(0);
  dingdent::synth::Deformation c = creased;
  c.profile = dingdent::synth::DeformationProfile::Creased;
  // Half the depth is a sharp line along the major axis: off the line it is shallower.
  EXPECT_NEAR(c.displacementLocal(0, 0), -0.8, 1e-12);
  EXPECT_LT(std::abs(c.displacementLocal(0, 3)), 0.75 * 0.8);
  dingdent::synth::Deformation f = creased;
  f.profile = dingdent::synth::DeformationProfile::FlatBottom;
  EXPECT_NEAR(f.displacementLocal(5, 0), -0.8 * std::pow(1 - std::pow(0.5, 4), 2), 1e-12) << "flat bottom";
  EXPECT_EQ(f.displacementLocal(10.0001, 0), 0.0);
  auto spec = flatScene("");
  spec.shape.waviness_amplitude_mm = 0.2;
  spec.shape.waviness_wavelength_mm = 200;
  const dingdent::synth::PanelSurface surface(spec.shape, spec.outline, {}, {});
  EXPECT_NEAR(surface.undeformedHeight({50, 0}), 0.2, 1e-9);
  EXPECT_NEAR(surface.undeformedHeight({-50, 0}), -0.2, 1e-9);
}

TEST(CorpusGenerator, RealScanSceneKeepsTheScanAndCarriesItsTruth) {
  const fs::path pcd = dingdent::synth::resolveDataFile("table_scene_mug_stereo_textured.pcd");
  if (!fs::exists(pcd)) GTEST_SKIP() << "skipped: " << pcd.string() << " is not there (../shared/data)";
  const auto specs = dingdent::synth::parseSceneSpecs(R"(
name: r
seed: 3
split: test
conditions: {source: real stereo scan}
real_scan: {file: table_scene_mug_stereo_textured.pcd, count: 2, organised: true, units: m}
)", "inline");
  dingdent::synth::SceneGenerator g;
  g.setSpec(specs.at(0));
  const auto scene = g.generate();
  ASSERT_TRUE(scene.real);
  ASSERT_EQ(scene.truth.deformations.size(), 2u);
  EXPECT_EQ(scene.truth.units, "m");
  EXPECT_EQ(scene.truth.split, "test");
  EXPECT_EQ(scene.truth.conditions.at("source"), "real stereo scan");
  EXPECT_EQ(scene.truth.deformations[0].conditions.at("placement"), "real scan");
  EXPECT_GT(scene.cloud->size(), 100000u) << "the table scene's valid points, in mm";
  for (const auto& t : scene.truth.deformations)
    EXPECT_LT(nearestDistance(*scene.cloud, t.center), 2.0) << "a truth on the displaced data";
  dingdent::test::TempDir dir;
  g.write(scene, dir.path().string());
  pcl::PointCloud<pcl::PointXYZ> grid;
  ASSERT_EQ(pcl::io::loadPCDFile((dir / "r.pcd").string(), grid), 0);
  EXPECT_EQ(grid.width, 640u) << "organised, as the sensor wrote it";
  EXPECT_EQ(grid.height, 480u);
  const auto truth = dingdent::evaluation::readGroundTruth((dir / "r.truth.json").string());
  EXPECT_EQ(truth.scan, "r.pcd");
  EXPECT_EQ(truth.units, "m");
}

// A validation draw (dingdent synth --redraw): the same distributions from another seed, every
// scene train; scene k is what the corpus with that seed would draw as scene k, and a seed
// whose scenes would meet the corpus's own (its test and sealed ones among them) is refused.
namespace {
YAML::Node withoutSplit(const std::string& yaml) {
  YAML::Node n = YAML::Load(yaml);
  n.remove("split");
  if (n["drawn"]) n["drawn"].remove("split");
  return n;
}
std::string emitted(const YAML::Node& n) {
  YAML::Emitter out;
  out << n;
  return out.c_str();
}
}  // namespace

TEST(CorpusRedraw, AValidationDrawIsTheDistributionsFromAnotherSeedAllTrain) {
  const auto redrawn = dingdent::synth::parseRedrawnCorpus(smokeSpec(), "smoke_corpus.yaml", {5000, 12});
  ASSERT_FALSE(redrawn.empty());
  EXPECT_LE(redrawn.size(), 12u);
  std::string reseeded = smokeSpec();
  reseeded.replace(reseeded.find("seed: 900"), 9, "seed: 5000");
  std::map<std::string, std::string> same_seed;
  for (const auto& e : dingdent::synth::parseSceneEntries(reseeded, "reseeded", {})) same_seed[e.name] = e.yaml;
  std::map<std::string, std::string> own;
  for (const auto& e : drawSmoke()) own[e.name] = e.yaml;
  for (const auto& e : redrawn) {
    const int k = sceneNumber(e.name);
    EXPECT_LE(k, 12) << e.name;
    EXPECT_EQ(e.split, "train") << e.name;
    EXPECT_EQ(YAML::Load(e.yaml)["seed"].as<long long>(), 5000 + k) << e.name;
    ASSERT_TRUE(same_seed.count(e.name)) << e.name;
    EXPECT_EQ(emitted(withoutSplit(e.yaml)), emitted(withoutSplit(same_seed.at(e.name)))) << e.name;
    if (own.count(e.name)) {
      EXPECT_NE(emitted(withoutSplit(e.yaml)), emitted(withoutSplit(own.at(e.name)))) << e.name;
    }
  }
  // Without --scenes, as many as the corpus has (those that need ../shared/data may be left out).
  const auto whole = dingdent::synth::parseRedrawnCorpus(smokeSpec(), "smoke_corpus.yaml", {5000, 0});
  EXPECT_GE(whole.size(), redrawn.size());
  EXPECT_LE(whole.size(), 30u);
}

TEST(CorpusRedraw, ASeedWhoseScenesMeetTheCorpussOwnIsRefused) {
  // The smoke corpus draws its 30 scenes from seeds 901-930.
  const auto refused = [](std::uint64_t seed, int scenes) {
    try {
      dingdent::synth::parseRedrawnCorpus(smokeSpec(), "smoke_corpus.yaml", {seed, scenes});
    } catch (const dingdent::InputError& e) {
      EXPECT_NE(std::string(e.what()).find("--redraw"), std::string::npos) << e.what();
      return true;
    }
    return false;
  };
  EXPECT_TRUE(refused(900, 0));   // the corpus itself
  EXPECT_TRUE(refused(871, 30));  // 872-901 meets 901
  EXPECT_TRUE(refused(929, 5));   // 930-934 meets 930
  EXPECT_FALSE(refused(870, 30)); // 871-900: clear
  EXPECT_FALSE(refused(930, 5));  // 931-935: clear
  EXPECT_THROW(dingdent::synth::parseRedrawnCorpus("scans:\n  - name: a\n", "list.yaml", {5000, 0}), dingdent::InputError);
}
