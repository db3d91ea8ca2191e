// classification.bounds' two decisions on one clear dent (a 24 x 1 mm cosine dent on a 1 mm
// grid): by probability (the default) the certainty is the model's and a rejection names the
// probability and the weakest evidence; a model file given by certainty_model is the one used;
// decision: bounds keeps the classifier's own certainty.
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "dented_grid.h"
#include "dingdent/common/error.h"
#include "dingdent/classification/certainty_model.h"
#include "dingdent/pipeline/certainty_model_file.h"
#include "dingdent/pipeline/chain.h"
#include "dingdent/pipeline/chain_runner.h"
#include "dingdent/pipeline/run_context.h"
#include "test_support.h"

using namespace dingdent;

namespace {
struct Decided {
  report::DeformationList kept, rejected;
};

// The chain below on a grid of n x n vertices `spacing` apart holding `bump`.
Decided decideOn(const std::string& bounds_settings, int n, float spacing, const test::Bump& bump, double scan_noise_mm) {
  const pipeline::Chain chain = pipeline::loadChainText(
      "- type: analysis.residual\n- type: classification.weighted\n- type: classification.bounds\n" + bounds_settings,
      "bounds.yaml");
  pipeline::RunContext context;
  context.input_path = "grid.ply";
  context.data.mesh = std::make_shared<geometry::TriangleMesh>(
      test::makeDeformedGrid(n, spacing, {bump}, 0.02f));
  context.min_size_mm = 10.0;
  context.max_size_mm = 40.0;
  const float centre = 0.5f * static_cast<float>(n - 1) * spacing;
  context.viewpoint.position = Eigen::Vector3f(centre, centre, 500.0f);
  context.viewpoint.source = "--viewpoint";
  context.scan_noise_mm = scan_noise_mm;
  pipeline::runChain(chain, context, true);
  return {context.data.deformations ? *context.data.deformations : report::DeformationList{},
          context.data.rejected ? *context.data.rejected : report::DeformationList{}};
}

// The one clear dent: 24 mm across, 1 mm deep, on a 1 mm grid.
Decided decide(const std::string& bounds_settings, double scan_noise_mm = 0.0) {
  return decideOn(bounds_settings, 121, 1.0f, test::Bump{60.0f, 60.0f, 24.0f, -1.0f}, scan_noise_mm);
}

// The built-in model with its intercept moved: every candidate then reads near 0 or near 1.
std::string modelFileWithIntercept(const test::TempDir& dir, double intercept) {
  classification::CertaintyModel model = pipeline::builtinCertaintyModel();
  model.intercept = intercept;
  const auto path = dir.path() / ("model" + std::to_string(static_cast<int>(intercept)) + ".yaml");
  test::writeTextFile(path, pipeline::certaintyModelYaml(model));
  return path.string();
}

bool anyReasonHas(const report::DeformationList& list, const std::string& text) {
  for (const auto& d : list)
    if (d.reason.find(text) != std::string::npos) return true;
  return false;
}
}  // namespace

TEST(BoundsDecision, ByProbabilityTheCertaintyIsTheModelsAndARejectionNamesItsEvidence) {
  const Decided built_in = decide("");
  ASSERT_EQ(built_in.kept.size(), 1u);
  EXPECT_GE(built_in.kept[0].certainty, 0.5);
  EXPECT_LE(built_in.kept[0].certainty, 1.0);

  test::TempDir dir;
  const Decided sure = decide("  certainty_model: " + modelFileWithIntercept(dir, 60.0) + "\n");
  ASSERT_EQ(sure.kept.size(), 1u) << "the model file given should be the one used";
  EXPECT_GT(sure.kept[0].certainty, 0.999);
  EXPECT_GT(sure.kept[0].certainty, built_in.kept[0].certainty) << "the built-in model was used instead";

  const Decided doubtful = decide("  certainty_model: " + modelFileWithIntercept(dir, -60.0) + "\n");
  EXPECT_TRUE(doubtful.kept.empty());
  EXPECT_TRUE(anyReasonHas(doubtful.rejected, "that it is real, below 0.50 (weakest evidence: "));
}

TEST(BoundsDecision, TheHandSetBoundsKeepTheClassifiersOwnCertainty) {
  const Decided by_bounds = decide("  decision: bounds\n");
  ASSERT_EQ(by_bounds.kept.size(), 1u);
  const Decided by_probability = decide("");
  ASSERT_EQ(by_probability.kept.size(), 1u);
  EXPECT_NE(by_bounds.kept[0].certainty, by_probability.kept[0].certainty);
  EXPECT_FALSE(anyReasonHas(by_bounds.rejected, "that it is real"));
}

TEST(BoundsDecision, AModelFileThatIsNotOneIsBadInputNamingIt) {
  test::TempDir dir;
  test::writeTextFile(dir.path() / "bad.yaml", "intercept: 1\nfeatures: []\n");
  try {
    decide("  certainty_model: " + (dir.path() / "bad.yaml").string() + "\n");
    FAIL() << "a model file without its features was used";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.yaml"), std::string::npos) << e.what();
  }
}

TEST(BoundsDecision, ADentWithinTwiceTheScansWhiteNoiseIsRejectedForIt) {
  // The dent is 1 mm deep on a mesh whose own noise is 0.02 mm: what the scanner read decides.
  const Decided quiet = decide("", 0.3);
  ASSERT_EQ(quiet.kept.size(), 1u) << "1 mm is more than 2 x 0.3 mm";
  const Decided noisy = decide("", 0.6);
  EXPECT_TRUE(noisy.kept.empty()) << "1 mm is less than 2 x 0.6 mm";
  EXPECT_TRUE(anyReasonHas(noisy.rejected, "x the scan's white noise 0.600 mm (min_depth_to_scan_noise)"));
  const Decided unbounded = decide("  min_depth_to_scan_noise: 0\n", 0.6);
  EXPECT_EQ(unbounded.kept.size(), 1u) << "0 switches the floor off";
}

TEST(BoundsDecision, APitDeeperThanHalfItsWidthIsRejectedWhereTheScanResolvesIt) {
  // 24 mm across on a 1 mm grid: 14 mm deep is a pocket or a hole, 8 mm is not rejected for its depth.
  const std::string reason = "(max_depth_to_extent)";
  const Decided pit = decideOn("", 121, 1.0f, test::Bump{60.0f, 60.0f, 24.0f, -14.0f}, 0.0);
  EXPECT_TRUE(pit.kept.empty());
  EXPECT_TRUE(anyReasonHas(pit.rejected, reason)) << "a 14 mm deep, 24 mm wide pit passed the depth bound";
  EXPECT_FALSE(anyReasonHas(decideOn("", 121, 1.0f, test::Bump{60.0f, 60.0f, 24.0f, -8.0f}, 0.0).rejected, reason));
  EXPECT_FALSE(anyReasonHas(decideOn("  max_depth_to_extent: 0\n", 121, 1.0f, test::Bump{60.0f, 60.0f, 24.0f, -14.0f}, 0.0).rejected,
                            reason))
      << "0 switches the bound off";
  // A 12 mm ding 8 mm tall at 4 mm spacing (as the chapter's car door's): one sample on its upper
  // half gives the spacing's width, not its own, and is not judged by it.
  const Decided spike = decideOn("", 41, 4.0f, test::Bump{80.0f, 80.0f, 12.0f, 8.0f}, 0.0);
  const report::Deformation* seen = nullptr;
  for (const auto* list : {&spike.kept, &spike.rejected})
    for (const auto& d : *list)
      if ((d.centroid - Eigen::Vector3d(80.0, 80.0, 5.0)).head<2>().norm() < 5.0) seen = &d;
  ASSERT_NE(seen, nullptr) << "the spike was not measured at all";
  EXPECT_LT(seen->width_mm, 16.0) << "measured as something else";
  EXPECT_GT(seen->depth_mm, 0.5 * seen->height_mm) << "the spike should read deeper than half its extent";
  EXPECT_EQ(seen->reason.find(reason), std::string::npos) << seen->reason;
}
