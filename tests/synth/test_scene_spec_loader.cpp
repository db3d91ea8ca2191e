#include <gtest/gtest.h>

#include <filesystem>
#include <iostream>
#include <string>

#include "dingdent/common/error.h"
#include "dingdent/synth/npz_model.h"
#include "dingdent/synth/scene_spec_loader.h"
#include "test_support.h"

using namespace dingdent::synth;

TEST(SceneSpecLoader, DefaultsMergeUnderEveryScanAndVaryExpands) {
  const std::string yaml = R"(
defaults:
  seed: 5
  panel: {shape: cylinder, radius_mm: 900, size_mm: [300, 200]}
  scanner: {viewpoint: [0, 0, 700], spacing_mm: 1.5, noise_sigma_mm: 0.05}
  operator: {min_size_mm: 10, max_size_mm: 40}
scans:
  - name: one
    scanner: {noise_sigma_mm: 0.2}
    deformations: [{type: ding, profile: gaussian, position: [10, 20], diameter_mm: 30, depth_mm: 1, ellipticity: 0.5, orientation_deg: 30}]
  - name: sweep
    vary:
      - {key: scanner.noise_sigma_mm, label: n, values: [0.02, 0.1]}
      - {key: seed, label: s, values: [1, 2, 3]}
)";
  const auto specs = parseSceneSpecs(yaml, "inline");
  ASSERT_EQ(specs.size(), 7u);
  EXPECT_EQ(specs[0].name, "one");
  EXPECT_EQ(specs[0].seed, 5u);
  EXPECT_EQ(specs[0].shape.type, ShapeType::Cylinder);
  EXPECT_DOUBLE_EQ(specs[0].scanner.noise_sigma_mm, 0.2);
  EXPECT_DOUBLE_EQ(specs[0].scanner.spacing_mm, 1.5);  // the rest of the map kept
  ASSERT_EQ(specs[0].deformations.size(), 1u);
  EXPECT_EQ(specs[0].deformations[0].profile, DeformationProfile::Gaussian);
  EXPECT_DOUBLE_EQ(specs[0].deformations[0].ellipticity, 0.5);
  EXPECT_EQ(specs[1].name, "sweep_n0p02_s1");
  EXPECT_DOUBLE_EQ(specs[1].scanner.noise_sigma_mm, 0.02);
  EXPECT_EQ(specs[1].seed, 1u);
  EXPECT_EQ(specs[6].name, "sweep_n0p1_s3");
  EXPECT_DOUBLE_EQ(specs[6].scanner.noise_sigma_mm, 0.1);
  EXPECT_DOUBLE_EQ(specs[6].min_size_mm, 10.0);
}

TEST(SceneSpecLoader, ASingleScanAtTopLevel) {
  const auto specs = parseSceneSpecs("name: lone\nseed: 18446744073709551615\nsampling: exact\nexact: {spacing_mm: 0.5}\n", "inline");
  ASSERT_EQ(specs.size(), 1u);
  EXPECT_EQ(specs[0].seed, 18446744073709551615ull);
  EXPECT_EQ(specs[0].sampling, Sampling::Exact);
  EXPECT_DOUBLE_EQ(specs[0].exact_spacing_mm, 0.5);
}

TEST(SceneSpecLoader, MistakesAreInputErrorsThatSayWhere) {
  auto where = [](const std::string& yaml) {
    try {
      parseSceneSpecs(yaml, "f.yaml");
    } catch (const dingdent::InputError& e) {
      return e.where();
    }
    return std::string("no error");
  };
  EXPECT_EQ(where("name: a\nscaner: {}\n"), "f.yaml.scaner");
  EXPECT_EQ(where("scans:\n  - name: a\n    scanner: {noise: 1}\n"), "f.yaml: scans[0].scanner.noise");
  EXPECT_EQ(where("name: a\ndeformations: [{type: bump, position: [0, 0]}]\n"), "f.yaml.deformations[0]");
  EXPECT_EQ(where("name: a\ndeformations: [{type: dent}]\n"), "f.yaml.deformations[0]");
  EXPECT_EQ(where("name: a\nfeatures: [{type: crease, height: 2}]\n"), "f.yaml.features[0].height");
  EXPECT_EQ(where("name: a\noutput: {format: pcd, mesh: true}\n"), "f.yaml.output.format");
  EXPECT_EQ(where("scans:\n  - name: a\n  - name: a\n"), "f.yaml: scans[1]");
  EXPECT_EQ(where("seed: 3\n"), "f.yaml");  // no name
  EXPECT_EQ(where("name: a\nseed: -1\n"), "f.yaml.seed");
  EXPECT_EQ(where("name: [unclosed\n"), "f.yaml");
  EXPECT_THROW(loadSceneSpecs("/nonexistent/spec.yaml"), dingdent::InputError);
}

// Every committed spec loads. One built on a car model (scans/ferrari.yaml) needs the model
// file beside the checkout (../shared/data), which a user's clone does not have: there it must
// fail with the one line naming the file, and the test says it checked only that.
TEST(SceneSpecLoader, CommittedSpecsAllLoad) {
  const auto dir = dingdent::test::sourceDir() / "scans";
  std::size_t files = 0, scans = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".yaml") continue;
    ++files;
    SCOPED_TRACE(entry.path().filename().string());
    const std::string text = dingdent::test::readTextFile(entry.path());
    if (text.find("shape: model") != std::string::npos && !std::filesystem::exists(dingdent::synth::resolveDataFile("ferrari_parts.npz"))) {
      try {
        loadSceneSpecs(entry.path().string());
        ADD_FAILURE() << "loaded although its model file is absent";
      } catch (const dingdent::InputError& e) {
        EXPECT_NE(std::string(e.what()).find("model file does not exist"), std::string::npos) << e.what();
      }
      std::cout << "[   NOTE   ] " << entry.path().filename().string()
                << ": its model data (../shared/data) is absent; checked only that loading it fails with one clear line\n";
      continue;
    }
    EXPECT_NO_THROW(scans += loadSceneSpecs(entry.path().string()).size());
  }
  EXPECT_GE(files, 2u);
  EXPECT_GE(scans, 20u);
}

TEST(SceneSpecLoader, YamlMergeKeysAreResolved) {
  const std::string yaml = R"(
scans:
  - name: a
    scanner: &s {viewpoint: [0, 0, 700], spacing_mm: 1.5, noise_sigma_mm: 0.05}
  - name: b
    scanner:
      <<: *s
      spacing_mm: 3
)";
  const auto specs = parseSceneSpecs(yaml, "inline");
  ASSERT_EQ(specs.size(), 2u);
  EXPECT_DOUBLE_EQ(specs[1].scanner.spacing_mm, 3.0);
  EXPECT_DOUBLE_EQ(specs[1].scanner.noise_sigma_mm, 0.05);
  EXPECT_DOUBLE_EQ(specs[1].scanner.viewpoint.z(), 700.0);
  EXPECT_DOUBLE_EQ(specs[0].scanner.spacing_mm, 1.5);
}

TEST(SceneSpecLoader, VaryOverListsNeedsOneNamePerValue) {
  const std::string good = R"(
name: s
vary:
  - key: deformations
    names: [small, large]
    values:
      - [{type: dent, position: [0, 0], diameter_mm: 10, depth_mm: 0.5}]
      - [{type: ding, position: [0, 0], diameter_mm: 40, depth_mm: 2}]
)";
  const auto specs = parseSceneSpecs(good, "inline");
  ASSERT_EQ(specs.size(), 2u);
  EXPECT_EQ(specs[0].name, "s_small");
  EXPECT_EQ(specs[1].name, "s_large");
  EXPECT_EQ(specs[1].deformations.at(0).type, DeformationType::Ding);
  EXPECT_DOUBLE_EQ(specs[1].deformations.at(0).diameter_mm, 40.0);
  const std::string bad = R"(
name: s
vary:
  - {key: seed, names: [a], values: [1, 2]}
)";
  EXPECT_THROW(parseSceneSpecs(bad, "inline"), dingdent::InputError);
}
