// The chapter's experiments on meshes with ground truth (scans/chapter/*.truth.json, meshed
// with `dingdent reconstruct` when the scan is a cloud):
//
//   chapter_experiments auto MESH TRUTH [L]      auto-threshold methods at the derived level (or L)
//   chapter_experiments sensitivity MESH TRUTH L  sigma vs s, the threshold moved 50 bins
//   chapter_experiments weighting [--noisy-fine]  uniform vs area weights, levels 4..10, on a
//                                                 flat synthetic mesh whose right half is 4x denser
//
// A deformation is "covered" when a feature node's cell centre lies within its radius (plus
// half a cell); a feature node is "far" when its centre is farther than radius + one cell
// from every deformation.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "dingdent/analysis/octree_analysis.h"
#include "dingdent/io/scan_reader.h"
#include "synthetic_panels.h"

using namespace dingdent;

namespace {

struct Truth {
  std::vector<Eigen::Vector3d> centers;
  std::vector<double> radii;
  double min_size = 5, max_size = 50;
};

Truth readTruth(const std::string& path) {
  std::ifstream in(path);
  const nlohmann::json j = nlohmann::json::parse(in);
  Truth t;
  for (const auto& d : j.at("deformations")) {
    t.centers.emplace_back(d.at("center")[0].get<double>(), d.at("center")[1].get<double>(), d.at("center")[2].get<double>());
    t.radii.push_back(d.at("radius_mm").get<double>());
  }
  if (j.contains("operator")) {
    t.min_size = j["operator"].value("min_size_mm", 5.0);
    t.max_size = j["operator"].value("max_size_mm", 50.0);
  }
  return t;
}

struct Score {
  int covered = 0, far = 0, features = 0;
};

Score score(const analysis::OctreeAnalysisResult& r, const Truth& t, int bin, bool sigma, bool use_xy_only = false) {
  Score sc;
  const auto& level = *r.level(r.analysis_level);
  const double cell = level.cell_size;
  std::vector<int> hit(t.centers.size(), 0);
  for (const auto& n : level.nodes) {
    if (!(n.weight > 0)) continue;
    if (r.histogram.binOf(sigma ? n.sigma : n.s) < bin) continue;
    ++sc.features;
    const auto c = n.cell();
    const Eigen::Vector3d p = r.origin + cell * Eigen::Vector3d(c.x + 0.5, c.y + 0.5, c.z + 0.5);
    bool near = false;
    for (std::size_t i = 0; i < t.centers.size(); ++i) {
      Eigen::Vector3d d = p - t.centers[i];
      if (use_xy_only) d.z() = 0;
      if (d.norm() <= t.radii[i] + 0.5 * cell) hit[i] = 1;
      if (d.norm() <= t.radii[i] + cell) near = true;
    }
    if (!near) ++sc.far;
  }
  for (int h : hit) sc.covered += h;
  return sc;
}

analysis::OctreeAnalysisResult analyse(geometry::TriangleMesh::ConstPtr mesh, const Truth& t, int level,
                                       analysis::Variant v, analysis::Metric m) {
  analysis::OctreeAnalysis a;
  a.setInputMesh(mesh);
  a.setSizeRange(t.min_size, t.max_size);
  a.setAnalysisLevel(level);
  a.setVariant(v);
  a.setMetric(m);
  analysis::OctreeAnalysisResult r;
  a.compute(r);
  return r;
}

int autoMode(const std::string& mesh_path, const std::string& truth_path, int level) {
  const io::Scan scan = io::readScan(mesh_path);
  if (!scan.mesh) {
    std::fprintf(stderr, "%s has no faces: mesh it first (dingdent reconstruct)\n", mesh_path.c_str());
    return 2;
  }
  const Truth t = readTruth(truth_path);
  std::printf("| scan | triangles | level (cell mm) | metric | method | bin | covered | far nodes | features / nodes |\n|---|---|---|---|---|---|---|---|---|\n");
  for (auto m : {analysis::Metric::S, analysis::Metric::Sigma}) {
    const auto r = analyse(scan.mesh, t, level, analysis::Variant::TriangleArea, m);
    for (const auto& method : analysis::autoThresholdMethods()) {
      const int bin = analysis::autoThresholdBin(r.histogram, method);
      const Score s = score(r, t, bin, m == analysis::Metric::Sigma);
      std::printf("| %s | %zu | %d (%.2f) | %s | %s | %d | %d/%zu | %d | %d / %zu |\n", mesh_path.substr(mesh_path.rfind('/') + 1).c_str(),
                  scan.mesh->triangleCount(), r.analysis_level, r.cellSize(r.analysis_level), analysis::metricName(m),
                  method.c_str(), bin, s.covered, t.centers.size(), s.far, s.features,
                  r.level(r.analysis_level)->nodes.size());
    }
  }
  return 0;
}

int sensitivityMode(const std::string& mesh_path, const std::string& truth_path, int level) {
  const io::Scan scan = io::readScan(mesh_path);
  if (!scan.mesh) return 2;
  const Truth t = readTruth(truth_path);
  std::printf("| metric | threshold | bin | value | covered | far nodes | features |\n|---|---|---|---|---|---|---|\n");
  for (auto m : {analysis::Metric::Sigma, analysis::Metric::S}) {
    const auto r = analyse(scan.mesh, t, level, analysis::Variant::TriangleArea, m);
    const bool sigma = m == analysis::Metric::Sigma;
    // The "good" threshold: the highest bin that still covers every deformation (the
    // chapter chose its thresholds by hand so that the results were comparable).
    int good = 1;
    for (int b = 256; b >= 1; --b)
      if (score(r, t, b, sigma).covered == static_cast<int>(t.centers.size())) {
        good = b;
        break;
      }
    const int autob = analysis::autoThresholdBin(r.histogram, analysis::kDefaultAutoMethod);
    for (auto [name, b] : std::vector<std::pair<const char*, int>>{{"good - 50", good - 50}, {"good", good}, {"good + 50", good + 50}, {"auto", autob}}) {
      const int bb = std::clamp(b, 1, 257);
      const Score s = score(r, t, bb, sigma);
      std::printf("| %s | %s | %d | %.4f | %d/%zu | %d | %d |\n", analysis::metricName(m), name, bb,
                  r.histogram.lowerEdge(bb), s.covered, t.centers.size(), s.far, s.features);
    }
  }
  return 0;
}

void splitInFour(geometry::TriangleMesh& m, std::size_t t) {
  const Eigen::Vector3i f = m.triangles[t];
  const Eigen::Vector3f a = m.vertices[f[0]], b = m.vertices[f[1]], c = m.vertices[f[2]];
  const int ab = static_cast<int>(m.vertices.size());
  m.vertices.push_back(0.5f * (a + b));
  m.vertices.push_back(0.5f * (b + c));
  m.vertices.push_back(0.5f * (c + a));
  m.triangles[t] = Eigen::Vector3i(f[0], ab, ab + 2);
  m.triangles.emplace_back(ab, f[1], ab + 1);
  m.triangles.emplace_back(ab + 2, ab + 1, f[2]);
  m.triangles.emplace_back(ab, ab + 1, ab + 2);
}

int weightingMode(bool noisy_fine) {
  // Flat 256 x 256 mm, 2 mm grid; right half (x > 128) split 1 -> 4 twice (16x the triangles),
  // small noise on the vertices of the coarse grid only; dents in both halves.
  test::PanelSpec spec;
  spec.size_x = spec.size_y = 256;
  spec.spacing = 2.0f;
  spec.noise = 0.02f;
  spec.bumps = {{64, 64, 24, -1.0f}, {64, 190, 16, -0.6f}, {190, 64, 24, -1.0f}, {190, 190, 16, -0.6f}};
  geometry::TriangleMesh m = test::makePanel(spec);
  for (int round = 0; round < 2; ++round) {
    const std::size_t n = m.triangleCount();
    for (std::size_t t = 0; t < n; ++t)
      if (m.centroid(t).x() > 128.0f) splitInFour(m, t);
  }
  // With --noisy-fine: noise on the new (fine) vertices too, so that the dense half is
  // noisier per triangle, as a denser scan of the same scanner would be.
  if (noisy_fine) {
    std::mt19937 rng(3);
    std::normal_distribution<float> noise(0.0f, 0.02f);
    const std::size_t coarse_vertices = static_cast<std::size_t>(129) * 129;
    for (std::size_t i = coarse_vertices; i < m.vertices.size(); ++i) m.vertices[i].z() += noise(rng);
  }
  auto mesh = std::make_shared<const geometry::TriangleMesh>(std::move(m));
  Truth t;
  for (const auto& b : spec.bumps) {
    t.centers.emplace_back(b.cx, b.cy, 0.0);
    t.radii.push_back(0.5 * b.diameter);
  }
  std::printf("%zu triangles (right half 16x denser)\n\n", mesh->triangleCount());
  std::printf("| level | cell mm | weighting | auto bin | covered (left, right) | far nodes (left, right) | features |\n|---|---|---|---|---|---|---|\n");
  for (int level = 4; level <= 10; level += 1)
    for (auto v : {analysis::Variant::TriangleUniform, analysis::Variant::TriangleArea}) {
      const auto r = analyse(mesh, t, level, v, analysis::Metric::Sigma);
      const int bin = analysis::autoThresholdBin(r.histogram, analysis::kDefaultAutoMethod);
      // Score per half.
      Truth left = t, right = t;
      left.centers = {t.centers[0], t.centers[1]};
      left.radii = {t.radii[0], t.radii[1]};
      right.centers = {t.centers[2], t.centers[3]};
      right.radii = {t.radii[2], t.radii[3]};
      const Score all = score(r, t, bin, true, true);
      const Score sl = score(r, left, bin, true, true), sr = score(r, right, bin, true, true);
      // far nodes per half: nodes far from every deformation, by side
      int far_left = 0, far_right = 0;
      {
        const auto& lv = *r.level(level);
        for (const auto& n : lv.nodes) {
          if (!(n.weight > 0) || r.histogram.binOf(n.sigma) < bin) continue;
          const auto c = n.cell();
          const Eigen::Vector3d p = r.origin + lv.cell_size * Eigen::Vector3d(c.x + 0.5, c.y + 0.5, c.z + 0.5);
          bool near = false;
          for (std::size_t i = 0; i < t.centers.size(); ++i)
            if (Eigen::Vector2d(p.x() - t.centers[i].x(), p.y() - t.centers[i].y()).norm() <= t.radii[i] + lv.cell_size) near = true;
          if (!near) (p.x() < 128 ? far_left : far_right)++;
        }
      }
      std::printf("| %d | %.2f | %s | %d | %d, %d | %d, %d | %d |\n", level, r.cellSize(level),
                  v == analysis::Variant::TriangleArea ? "area" : "uniform", bin, sl.covered, sr.covered, far_left,
                  far_right, all.features);
    }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc >= 4 && !std::strcmp(argv[1], "auto")) return autoMode(argv[2], argv[3], argc >= 5 ? std::atoi(argv[4]) : -1);
  if (argc >= 5 && !std::strcmp(argv[1], "sensitivity")) return sensitivityMode(argv[2], argv[3], std::atoi(argv[4]));
  if (argc >= 2 && !std::strcmp(argv[1], "weighting"))
    return weightingMode(argc >= 3 && !std::strcmp(argv[2], "--noisy-fine"));
  std::fprintf(stderr, "usage: chapter_experiments auto MESH TRUTH | sensitivity MESH TRUTH LEVEL | weighting\n");
  return 2;
}
