// The certainty model's YAML file: written and read back unchanged, refused with its position
// when it does not fit this build, and the built-in one is this build's.
#include <gtest/gtest.h>

#include "dingdent/common/error.h"
#include "dingdent/pipeline/certainty_model_file.h"

using namespace dingdent;

namespace {
classification::CertaintyModel someModel() {
  classification::CertaintyModel m;
  m.features = classification::evidenceNames();
  const auto n = static_cast<Eigen::Index>(m.features.size());
  m.intercept = -1.25;
  m.weights = Eigen::VectorXd::LinSpaced(n, -1.0, 2.0);
  m.mean = Eigen::VectorXd::LinSpaced(n, 0.5, 3.0);
  m.scale = Eigen::VectorXd::Constant(n, 0.75);
  m.fitted_on = "a test";
  return m;
}
}  // namespace

TEST(CertaintyModelFile, WrittenAndReadBackGivesTheSameProbabilities) {
  const auto model = someModel();
  const auto back = pipeline::parseCertaintyModel(pipeline::certaintyModelYaml(model), "m.yaml");
  EXPECT_EQ(back.features, model.features);
  EXPECT_EQ(back.fitted_on, "a test");
  const Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(model.weights.size(), 1.0, 2.0);
  EXPECT_NEAR(back.probability(x), model.probability(x), 1e-6);
}

TEST(CertaintyModelFile, AFeatureThisBuildDoesNotMeasureIsRefusedWithItsLine) {
  std::string text = pipeline::certaintyModelYaml(someModel());
  const auto at = text.find("samples_across");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 14, "samples_around");
  try {
    pipeline::parseCertaintyModel(text, "mine.yaml");
    FAIL() << "a model with an unknown feature was read";
  } catch (const InputError& e) {
    EXPECT_NE(e.where().find("mine.yaml:"), std::string::npos) << e.what();
    EXPECT_NE(e.problem().find("samples_around"), std::string::npos) << e.what();
  }
  EXPECT_THROW(pipeline::parseCertaintyModel("intercept: [1, 2]\n", "a.yaml"), InputError);
  EXPECT_THROW(pipeline::parseCertaintyModel("intercept: .nan\nfeatures: []\n", "b.yaml"), InputError);
  EXPECT_THROW(pipeline::parseCertaintyModel("{ unclosed", "c.yaml"), InputError);
  EXPECT_THROW(pipeline::readCertaintyModel("/nonexistent/model.yaml"), InputError);
}

TEST(CertaintyModelFile, TheBuiltInModelIsFittedForThisBuildsEvidence) {
  const auto& model = pipeline::builtinCertaintyModel();
  EXPECT_EQ(model.features, classification::evidenceNames());
  EXPECT_FALSE(model.fitted_on.empty());
  // Fitted, not a placeholder: some evidence carries weight.
  EXPECT_GT(model.weights.cwiseAbs().maxCoeff(), 0.1);
}

TEST(CertaintyModelFile, OnADenseScanTheResamplingPatternsWeakestEvidenceIsItsAreaAndItsDentIsReported) {
  // The evidence measured on the 10 M-point bench panel (bench/full_chain, POINTS=10000000,
  // --min-size 5, --viewpoint 80,-150,900): a resampling pattern 0.03 mm deep, a few vertices
  // spread over 5 mm, and the panel's 12 mm, 0.5 mm dent. Session 8's model rejected the
  // pattern (p 0.44-0.49 for the four such); the model refitted with `continuation` and the
  // sparse patches kept (session 9) reads it at p 0.54: its area is still what weighs most
  // against it, and the dent far outweighs it. (Since session 10 such a pattern is rejected
  // before the model is asked: 0.03 mm is less than twice the scanner's 0.05 mm white noise,
  // classification.bounds' min_depth_to_scan_noise.)
  const auto& model = pipeline::builtinCertaintyModel();
  Eigen::VectorXd pattern(14), dent(14);
  pattern << 1.9159, 1.4421, 2.3955, 0.0334, 0.1916, 0.8018, 1.0, 1.0, -0.1216, -4.8926, -0.0264, 0.0, -1.7232, 0.1331;
  dent << 3.5397, 3.4273, 3.2775, 0.9154, 0.8886, 0.9676, 1.0, 0.9989, -0.0418, -3.1743, 0.0002, 0.0, 2.7289, 0.0467;
  ASSERT_EQ(model.features.size(), 14u);
  ASSERT_EQ(model.features[12], "area_to_min_disc");
  ASSERT_EQ(model.features[13], "continuation");
  EXPECT_EQ(model.features[model.weakestEvidence(pattern)], "area_to_min_disc");
  EXPECT_LT(model.probability(pattern), 0.7);
  EXPECT_GT(model.probability(dent), 0.95);
}
