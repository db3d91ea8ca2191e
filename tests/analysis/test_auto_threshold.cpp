// The automatic threshold (the default) on synthetic panels with deformations of known place
// and size: its feature nodes must cover every deformation and stay away from the rest.
#include <gtest/gtest.h>

#include <cmath>

#include "dingdent/analysis/octree_analysis.h"
#include "synthetic_panels.h"

using namespace dingdent;

namespace {

struct Coverage {
  int covered = 0;
  int far = 0;
  std::size_t features = 0;
  std::size_t nodes = 0;
};

Coverage coverage(const test::PanelSpec& spec, double min_size, double max_size, analysis::Metric metric) {
  auto mesh = std::make_shared<const geometry::TriangleMesh>(test::makePanel(spec));
  analysis::OctreeAnalysis a;
  a.setInputMesh(mesh);
  a.setSizeRange(min_size, max_size);
  a.setMetric(metric);
  analysis::OctreeAnalysisResult r;
  a.compute(r);
  EXPECT_EQ(r.threshold.mode, analysis::ThresholdMode::Auto);
  const auto& level = *r.level(r.analysis_level);
  const double cell = level.cell_size;
  std::vector<int> hit(spec.bumps.size(), 0);
  Coverage c;
  c.features = r.feature_nodes.size();
  c.nodes = level.nodes.size();
  for (auto j : r.feature_nodes) {
    const auto k = level.nodes[j].cell();
    const double x = r.origin.x() + (k.x + 0.5) * cell, y = r.origin.y() + (k.y + 0.5) * cell;
    bool near = false;
    for (std::size_t b = 0; b < spec.bumps.size(); ++b) {
      const double d = std::hypot(x - spec.bumps[b].cx, y - spec.bumps[b].cy), R = 0.5 * spec.bumps[b].diameter;
      if (d <= R) hit[b] = 1;
      if (d <= R + cell) near = true;
    }
    if (!near) ++c.far;
  }
  for (int h : hit) c.covered += h;
  return c;
}

}  // namespace

TEST(AutoThreshold, CoversTheDentsOfAFlatNoisyPanelAndNothingFarFromThem) {
  test::PanelSpec spec;
  spec.size_x = 300;
  spec.size_y = 200;
  spec.noise = 0.01f;
  spec.bumps = {{80, 70, 30, -1.0f}, {220, 130, 25, 0.8f}};
  for (auto metric : {analysis::Metric::S, analysis::Metric::Sigma}) {
    const Coverage c = coverage(spec, 15, 40, metric);
    EXPECT_EQ(c.covered, 2) << analysis::metricName(metric);
    EXPECT_EQ(c.far, 0) << analysis::metricName(metric);
  }
}

TEST(AutoThreshold, CoversTheDentsOfACurvedPanel) {
  test::PanelSpec spec;
  spec.size_x = 300;
  spec.size_y = 200;
  spec.noise = 0.01f;
  spec.curvature_radius = 800;
  spec.bumps = {{100, 100, 30, -1.0f}, {220, 60, 20, -0.6f}};
  const Coverage c = coverage(spec, 15, 40, analysis::Metric::S);
  EXPECT_EQ(c.covered, 2);
  EXPECT_LE(c.far, 0.02 * c.nodes);  // the noise tail above median + 2.5 MAD; measured 12 of 748
}

TEST(AutoThreshold, NoisierPanelStillCoversTheDentsWithFewStrayNodes) {
  test::PanelSpec spec;
  spec.size_x = 400;
  spec.size_y = 300;
  spec.noise = 0.02f;
  spec.bumps = {{80, 80, 20, -0.5f}, {250, 200, 40, -1.0f}, {320, 90, 30, 0.7f}, {150, 220, 15, -0.3f}};
  const Coverage c = coverage(spec, 12, 50, analysis::Metric::S);
  EXPECT_EQ(c.covered, 4);
  EXPECT_LE(c.far, 0.02 * c.nodes);
}
