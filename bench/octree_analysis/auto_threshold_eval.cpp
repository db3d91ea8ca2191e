// Measures the automatic threshold methods on synthetic panels with dents and dings of known
// place and size (flat, curved, noisy, uneven density, with a character line). For every
// panel, cell fraction, metric and method it prints how many deformations have at least
// one feature node inside them and how many feature nodes lie far from every deformation.
//
//   auto_threshold_eval [--quick]
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "dingdent/analysis/octree_analysis.h"
#include "synthetic_panels.h"

using namespace dingdent;

namespace {

struct Scenario {
  std::string name;
  test::PanelSpec spec;
  double min_size, max_size;
};

std::vector<Scenario> scenarios() {
  std::vector<Scenario> out;
  auto base = [] {
    test::PanelSpec s;
    s.size_x = 400;
    s.size_y = 300;
    s.spacing = 1.0f;
    s.noise = 0.02f;
    s.bumps = {{80, 80, 20, -0.5f}, {250, 200, 40, -1.0f}, {320, 90, 30, 0.7f}, {150, 220, 15, -0.3f}};
    return s;
  };
  {
    Scenario c{"flat, noise 0.02", base(), 12, 50};
    out.push_back(c);
  }
  {
    Scenario c{"curved R1000, noise 0.02", base(), 12, 50};
    c.spec.curvature_radius = 1000;
    out.push_back(c);
  }
  {
    Scenario c{"flat, noise 0.05", base(), 12, 50};
    c.spec.noise = 0.05f;
    out.push_back(c);
  }
  {
    Scenario c{"curved R600, noise 0.05, uneven density", base(), 12, 50};
    c.spec.noise = 0.05f;
    c.spec.curvature_radius = 600;
    c.spec.warp = 2.0f;  // spacing 0.5 .. 1.5 mm
    out.push_back(c);
  }
  {
    Scenario c{"flat, noise 0.02, character line", base(), 12, 50};
    c.spec.crease_height = 3.0f;
    c.spec.crease_x = 200;
    c.spec.crease_width = 6.0f;
    out.push_back(c);
  }
  {
    Scenario c{"flat, noise 0.1 (heavy)", base(), 12, 50};
    c.spec.noise = 0.1f;
    out.push_back(c);
  }
  {
    Scenario c{"flat, fine mesh 0.5 mm, noise 0.03", base(), 12, 50};
    c.spec.spacing = 0.5f;
    c.spec.noise = 0.03f;
    out.push_back(c);
  }
  return out;
}

struct Score {
  int detected = 0, total = 0, far = 0, features = 0, nodes = 0;
};

Score score(const analysis::OctreeAnalysisResult& r, const test::PanelSpec& spec, int bin, bool sigma) {
  Score sc;
  const auto& level = *r.level(r.analysis_level);
  const double cell = level.cell_size;
  std::vector<int> hit(spec.bumps.size(), 0);
  for (const auto& n : level.nodes) {
    if (!(n.weight > 0)) continue;
    ++sc.nodes;
    const double v = sigma ? n.sigma : n.s;
    if (r.histogram.binOf(v) < bin) continue;
    ++sc.features;
    const auto c = n.cell();
    const double x = r.origin.x() + (c.x + 0.5) * cell, y = r.origin.y() + (c.y + 0.5) * cell;
    bool near = false;
    for (std::size_t b = 0; b < spec.bumps.size(); ++b) {
      const double d = std::hypot(x - spec.bumps[b].cx, y - spec.bumps[b].cy), R = 0.5 * spec.bumps[b].diameter;
      if (d <= R) hit[b] = 1;
      if (d <= R + 0.75 * cell) near = true;
    }
    if (spec.crease_height != 0.0f && std::abs(x - spec.crease_x) <= spec.crease_width + 0.75 * cell) near = true;
    if (!near) ++sc.far;
  }
  for (int h : hit) sc.detected += h;
  sc.total = static_cast<int>(spec.bumps.size());
  return sc;
}

}  // namespace

int main(int argc, char** argv) {
  const bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
  const std::vector<double> fractions = quick ? std::vector<double>{0.5} : std::vector<double>{0.5, 1.0, 1.5};
  std::vector<std::string> methods = analysis::autoThresholdMethods();
  for (const char* k : {"2", "2.5", "4"}) methods.push_back(std::string("noise_floor_k") + k);
  std::map<std::string, std::map<std::string, Score>> totals;  // metric/fraction -> method -> sum
  for (const auto& sc : scenarios()) {
    auto mesh = std::make_shared<const geometry::TriangleMesh>(test::makePanel(sc.spec));
    std::printf("\n## %s (%zu triangles, size range %.0f-%.0f mm)\n", sc.name.c_str(), mesh->triangleCount(),
                sc.min_size, sc.max_size);
    std::printf("| fraction | level | cell mm | metric | method | bin | detected | far nodes | features / nodes |\n");
    std::printf("|---|---|---|---|---|---|---|---|---|\n");
    for (double f : fractions)
      for (auto metric : {analysis::Metric::S, analysis::Metric::Sigma}) {
        analysis::OctreeAnalysis a;
        a.setInputMesh(mesh);
        a.setSizeRange(sc.min_size, sc.max_size);
        a.setCellFraction(f);
        a.setMetric(metric);
        a.setThresholdMode(analysis::ThresholdMode::Bin);
        a.setThresholdBin(257);
        analysis::OctreeAnalysisResult r;
        a.compute(r);
        for (const auto& m : methods) {
          const int bin = m.rfind("noise_floor_k", 0) == 0
                              ? analysis::noiseFloorBin(r.histogram, std::stod(m.substr(13)))
                              : analysis::autoThresholdBin(r.histogram, m);
          const Score s = score(r, sc.spec, bin, metric == analysis::Metric::Sigma);
          std::printf("| %.2f | %d | %.2f | %s | %s | %d | %d/%d | %d | %d / %d |\n", f, r.analysis_level,
                      r.cellSize(r.analysis_level), analysis::metricName(metric), m.c_str(), bin, s.detected,
                      s.total, s.far, s.features, s.nodes);
          Score& t = totals[std::string(analysis::metricName(metric)) + " f=" + std::to_string(f).substr(0, 4)][m];
          t.detected += s.detected;
          t.total += s.total;
          t.far += s.far;
          t.features += s.features;
          t.nodes += s.nodes;
        }
      }
  }
  std::printf("\n## Totals over all panels\n| metric, fraction | method | detected | far nodes | features |\n|---|---|---|---|---|\n");
  for (const auto& [k, per] : totals)
    for (const auto& [m, t] : per)
      std::printf("| %s | %s | %d/%d | %d | %d |\n", k.c_str(), m.c_str(), t.detected, t.total, t.far, t.features);
  return 0;
}
