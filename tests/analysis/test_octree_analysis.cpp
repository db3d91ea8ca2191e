// Octree analysis: sigma, s and the octree against closed forms and brute force.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>

#include "dingdent/analysis/octree_analysis.h"
#include "dingdent/common/error.h"
#include "synthetic_panels.h"
#include "test_support.h"

using namespace dingdent;
using analysis::OctreeAnalysis;
using analysis::OctreeAnalysisResult;
using analysis::Variant;

namespace {

geometry::TriangleMesh::ConstPtr share(geometry::TriangleMesh m) {
  return std::make_shared<const geometry::TriangleMesh>(std::move(m));
}

OctreeAnalysisResult run(geometry::TriangleMesh::ConstPtr mesh, Variant v, int level, std::vector<int> extra = {},
                         int threads = 0) {
  OctreeAnalysis a;
  a.setInputMesh(mesh);
  a.setVariant(v);
  a.setAnalysisLevel(level);
  a.setLevels(std::move(extra));
  a.setNumberOfThreads(threads);
  OctreeAnalysisResult r;
  a.compute(r);
  return r;
}

const Variant kAllVariants[] = {Variant::TriangleArea, Variant::TriangleUniform, Variant::PointUniform};

}  // namespace

TEST(OctreeAnalysis, RootCubeIsCentredOnTheBoundingBoxWithItsLargestSide) {
  geometry::TriangleMesh m;
  m.vertices = {{0, 0, 0}, {10, 0, 0}, {0, 4, 2}, {10, 4, 0}};
  m.triangles = {{0, 1, 3}, {0, 3, 2}};
  const auto r = run(share(m), Variant::TriangleArea, 2);
  EXPECT_DOUBLE_EQ(r.root_size, 10.0);
  EXPECT_NEAR(r.origin.x(), 0.0, 1e-12);
  EXPECT_NEAR(r.origin.y(), -3.0, 1e-12);
  EXPECT_NEAR(r.origin.z(), -4.0, 1e-12);
  ASSERT_NE(r.level(2), nullptr);
  EXPECT_DOUBLE_EQ(r.level(2)->cell_size, 2.5);
  // Levels L-1, L, L+1 are computed; s only at L.
  ASSERT_EQ(r.levels.size(), 3u);
  EXPECT_EQ(r.levels[0].level, 1);
  EXPECT_EQ(r.levels[2].level, 3);
  EXPECT_TRUE(r.level(2)->has_s);
  EXPECT_FALSE(r.level(1)->has_s);
  EXPECT_TRUE(std::isnan(r.level(3)->nodes.front().s));
}

TEST(OctreeAnalysis, SigmaIsZeroOnAFlatPatch) {
  auto mesh = share(test::makeGridMesh(41, 0.5f));
  for (Variant v : kAllVariants) {
    const auto r = run(mesh, v, 3, {1, 5});
    for (const auto& level : r.levels)
      for (const auto& n : level.nodes) {
        EXPECT_NEAR(n.sigma, 0.0f, 1e-6f) << analysis::variantName(v) << " level " << level.level;
        EXPECT_NEAR(n.mean_normal.z(), 1.0f, 1e-6f);
        if (level.has_s) {
          EXPECT_NEAR(n.s, 0.0f, 1e-6f);
        }
      }
    for (float s : r.triangle_s) EXPECT_NEAR(s, 0.0f, 1e-6f);
  }
}

TEST(OctreeAnalysis, TwoFacetFoldMatchesTheClosedForm) {
  for (double deg : {5.0, 30.0, 60.0, 90.0, 150.0}) {
    const double th = deg * M_PI / 180.0;
    geometry::TriangleMesh m;
    // Shared edge (0,0,0)-(0,1,0); facet A in z = 0, facet B rotated by theta about it.
    m.vertices = {{0, 0, 0}, {0, 1, 0}, {-1, 0.5f, 0}, {float(std::cos(th)), 0.5f, float(std::sin(th))}};
    m.triangles = {{0, 1, 2}, {0, 3, 1}};
    auto mesh = share(m);
    for (Variant v : {Variant::TriangleArea, Variant::TriangleUniform}) {
      const auto r = run(mesh, v, 0);
      const auto& root = r.level(0)->nodes;
      ASSERT_EQ(root.size(), 1u);
      EXPECT_EQ(root[0].count, 2u);
      EXPECT_NEAR(root[0].sigma, std::sin(th / 2), 1e-5) << deg;
      EXPECT_NEAR(root[0].mean_normal.norm(), std::cos(th / 2), 1e-5) << deg;
      EXPECT_NEAR(root[0].mean_normal.x(), -std::sin(th) / 2, 1e-5);
      EXPECT_NEAR(root[0].weight, v == Variant::TriangleArea ? 1.0 : 2.0, 1e-5);
    }
  }
}

namespace {

struct BruteNode {
  double w = 0;
  Eigen::Vector3d wn = Eigen::Vector3d::Zero();
  std::uint32_t count = 0;
  std::vector<std::pair<double, Eigen::Vector3d>> members;
  double sigma = 0;
};

// Straight from the definitions: root cube, cell of the centroid (or vertex), eq. 4-6 with
// the explicit sum over |n_i - m|^2.
std::map<std::uint64_t, BruteNode> bruteLevel(const geometry::TriangleMesh& m, Variant v, int k) {
  Eigen::Vector3d lo = m.vertices[0].cast<double>(), hi = lo;
  for (const auto& p : m.vertices) {
    lo = lo.cwiseMin(p.cast<double>());
    hi = hi.cwiseMax(p.cast<double>());
  }
  const double root = (hi - lo).maxCoeff();
  const Eigen::Vector3d origin = 0.5 * (lo + hi) - Eigen::Vector3d::Constant(0.5 * root);
  const double cells = std::ldexp(1.0, k);
  auto keyOf = [&](const Eigen::Vector3f& p) {
    std::uint32_t c[3];
    for (int a = 0; a < 3; ++a) {
      double f = std::floor((double(p[a]) - origin[a]) * (cells / root));
      c[a] = static_cast<std::uint32_t>(std::clamp(f, 0.0, cells - 1));
    }
    return analysis::mortonEncode(c[0], c[1], c[2]);
  };
  std::vector<std::pair<Eigen::Vector3f, std::pair<double, Eigen::Vector3d>>> elems;
  if (v == Variant::PointUniform) {
    std::vector<Eigen::Vector3d> vn(m.vertices.size(), Eigen::Vector3d::Zero());
    for (std::size_t t = 0; t < m.triangles.size(); ++t)
      for (int a = 0; a < 3; ++a) vn[m.triangles[t][a]] += m.faceNormalScaled(t).cast<double>();
    for (std::size_t i = 0; i < m.vertices.size(); ++i)
      if (vn[i].norm() > 0) elems.push_back({m.vertices[i], {1.0, vn[i].normalized()}});
  } else {
    for (std::size_t t = 0; t < m.triangles.size(); ++t) {
      const Eigen::Vector3d n = m.faceNormalScaled(t).cast<double>();
      const double w = v == Variant::TriangleArea ? 0.5 * n.norm() : 1.0;
      elems.push_back({m.centroid(t), {w, n.normalized()}});
    }
  }
  std::map<std::uint64_t, BruteNode> nodes;
  for (const auto& e : elems) {
    BruteNode& b = nodes[keyOf(e.first)];
    b.w += e.second.first;
    b.wn += e.second.first * e.second.second;
    ++b.count;
    b.members.push_back(e.second);
  }
  for (auto& [key, b] : nodes) {
    const Eigen::Vector3d mean = b.wn / b.w;
    double acc = 0;
    for (const auto& [w, n] : b.members) acc += w * (n - mean).squaredNorm();
    b.sigma = std::sqrt(acc / b.w);
  }
  return nodes;
}

geometry::TriangleMesh randomMesh(unsigned seed, int nv, int nt) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  geometry::TriangleMesh m;
  for (int i = 0; i < nv; ++i) m.vertices.emplace_back(100 * u(rng), 60 * u(rng), 20 * u(rng));
  // Small triangles around random seeds, so that nodes hold several triangles.
  std::uniform_int_distribution<int> pick(0, nv - 1);
  for (int t = 0; t < nt; ++t) {
    const int a = pick(rng);
    const Eigen::Vector3f c = m.vertices[a];
    const int b = static_cast<int>(m.vertices.size());
    m.vertices.push_back(c + Eigen::Vector3f(3 * u(rng), 3 * u(rng) - 1.5f, 3 * u(rng) - 1.5f));
    m.vertices.push_back(c + Eigen::Vector3f(3 * u(rng) - 1.5f, 3 * u(rng), 3 * u(rng) - 1.5f));
    m.triangles.emplace_back(a, b, b + 1);
  }
  return m;
}

}  // namespace

TEST(OctreeAnalysis, EqualsBruteForceOnRandomMeshesForEveryVariant) {
  for (unsigned seed : {1u, 2u, 3u}) {
    auto mesh = share(randomMesh(seed, 400, 3000));
    for (Variant v : kAllVariants) {
      const auto r = run(mesh, v, 3, {1, 5});
      std::map<int, std::map<std::uint64_t, BruteNode>> brute;
      for (const auto& level : r.levels) {
        brute[level.level] = bruteLevel(*mesh, v, level.level);
        const auto& b = brute[level.level];
        ASSERT_EQ(level.nodes.size(), b.size()) << analysis::variantName(v) << " level " << level.level;
        for (const auto& n : level.nodes) {
          auto it = b.find(n.key);
          ASSERT_NE(it, b.end());
          EXPECT_EQ(n.count, it->second.count);
          EXPECT_NEAR(n.weight, it->second.w, 1e-4 * std::max(1.0, it->second.w));
          EXPECT_NEAR((n.mean_normal.cast<double>() - it->second.wn / it->second.w).norm(), 0.0, 1e-5);
          EXPECT_NEAR(n.sigma, it->second.sigma, 1e-4) << analysis::variantName(v) << " level " << level.level;
        }
      }
      // s (eq. 7) from the brute-force sigmas, at each analysis level.
      for (int k : {1, 3, 5}) {
        const auto* level = r.level(k);
        ASSERT_NE(level, nullptr);
        ASSERT_TRUE(level->has_s);
        for (const auto& n : level->nodes) {
          const double parent = brute[k - 1].at(n.key >> 3).sigma;
          double sum = 0;
          int children = 0;
          for (std::uint64_t c = n.key << 3; c < (n.key << 3) + 8; ++c) {
            auto it = brute[k + 1].find(c);
            if (it != brute[k + 1].end()) {
              sum += it->second.sigma;
              ++children;
            }
          }
          ASSERT_GT(children, 0);
          const double s = (parent + brute[k].at(n.key).sigma + sum / children) / 3.0;
          EXPECT_NEAR(n.s, s, 1e-4) << analysis::variantName(v) << " level " << k;
        }
      }
    }
  }
}

TEST(OctreeAnalysis, DeepLevelsWhoseKeysDoNotFitBesideTheIndex) {
  // Level 19: keys of 3 * 20 bits plus a 12-bit element index exceed 64 bits (the fallback sort).
  auto mesh = share(randomMesh(9, 400, 3000));
  const auto r = run(mesh, Variant::TriangleArea, 19);
  for (int k : {18, 19, 20}) {
    const auto b = bruteLevel(*mesh, Variant::TriangleArea, k);
    const auto* level = r.level(k);
    ASSERT_NE(level, nullptr);
    ASSERT_EQ(level->nodes.size(), b.size()) << "level " << k;
    for (const auto& n : level->nodes) {
      auto it = b.find(n.key);
      ASSERT_NE(it, b.end());
      EXPECT_EQ(n.count, it->second.count);
      EXPECT_NEAR(n.sigma, it->second.sigma, 1e-4);
    }
  }
}

TEST(OctreeAnalysis, LargeMeshMatchesBruteForceCountsAndWeights) {
  // Large enough (300k triangles) for the sort and the reductions to split the work into
  // several chunks, with one and two threads.
  test::PanelSpec spec;
  spec.size_x = 400;
  spec.size_y = 375;
  spec.noise = 0.05f;
  spec.curvature_radius = 300;
  spec.bumps = {{100, 100, 40, -2.0f}};
  auto mesh = share(test::makePanel(spec));
  ASSERT_GT(mesh->triangleCount(), 290000u);
  for (int threads : {1, 2})
    for (Variant v : kAllVariants) {
      const auto r = run(mesh, v, 6, {}, threads);
      for (int k : {5, 6, 7}) {
        std::map<std::uint64_t, std::pair<std::uint32_t, double>> brute;
        if (v == Variant::PointUniform) {
          for (const auto& p : mesh->vertices) {
            auto& b = brute[r.cellKey(p, k)];
            ++b.first;
            b.second += 1.0;
          }
        } else {
          for (std::size_t t = 0; t < mesh->triangleCount(); ++t) {
            auto& b = brute[r.cellKey(mesh->centroid(t), k)];
            ++b.first;
            b.second += v == Variant::TriangleArea ? mesh->triangleArea(t) : 1.0;
          }
        }
        const auto* level = r.level(k);
        ASSERT_NE(level, nullptr);
        ASSERT_EQ(level->nodes.size(), brute.size())
            << analysis::variantName(v) << " level " << k << ", " << threads << " threads";
        std::size_t j = 0;
        for (const auto& [key, b] : brute) {
          const auto& n = level->nodes[j++];
          ASSERT_EQ(n.key, key);
          ASSERT_EQ(n.count, b.first);
          ASSERT_NEAR(n.weight, b.second, 1e-4 * b.second);
        }
      }
    }
}

TEST(OctreeAnalysis, PerTriangleAndPerVertexSFollowTheLevelLNodes) {
  test::PanelSpec spec;
  spec.size_x = spec.size_y = 60;
  spec.noise = 0.05f;
  spec.bumps = {{30, 30, 20, -1.0f}};
  auto mesh = share(test::makePanel(spec));
  for (Variant v : kAllVariants) {
    const auto r = run(mesh, v, 4);
    const auto* level = r.level(4);
    ASSERT_EQ(r.triangle_s.size(), mesh->triangleCount());
    ASSERT_EQ(r.vertex_s.size(), mesh->vertexCount());
    if (v == Variant::PointUniform) {
      for (std::size_t i = 0; i < mesh->vertexCount(); i += 37)
        EXPECT_EQ(r.vertex_s[i], level->nodes[level->find(r.cellKey(mesh->vertices[i], 4))].s);
    } else {
      for (std::size_t t = 0; t < mesh->triangleCount(); t += 37)
        EXPECT_EQ(r.triangle_s[t], level->nodes[level->find(r.cellKey(mesh->centroid(t), 4))].s);
      const std::size_t nx = 61;
      const std::size_t v1 = nx + 1;  // interior vertex: 6 incident triangles
      // Every vertex shows the highest s of its triangles.
      std::vector<float> highest(mesh->vertexCount(), 0.0f);
      int count = 0;
      for (std::size_t t = 0; t < mesh->triangleCount(); ++t)
        for (int a = 0; a < 3; ++a) {
          const std::size_t v = static_cast<std::size_t>(mesh->triangles[t][a]);
          highest[v] = std::max(highest[v], r.triangle_s[t]);
          count += v == v1;
        }
      EXPECT_EQ(count, 6);
      EXPECT_EQ(r.vertex_s, highest);
    }
  }
}

namespace {
// Splits triangle t into four by its edge midpoints (same plane, same total area).
void splitInFour(geometry::TriangleMesh& m, std::size_t t) {
  const Eigen::Vector3i f = m.triangles[t];
  const Eigen::Vector3f a = m.vertices[f[0]], b = m.vertices[f[1]], c = m.vertices[f[2]];
  const int ab = static_cast<int>(m.vertices.size());
  m.vertices.push_back(0.5f * (a + b));
  m.vertices.push_back(0.5f * (b + c));
  m.vertices.push_back(0.5f * (c + a));
  const int bc = ab + 1, ca = ab + 2;
  m.triangles[t] = Eigen::Vector3i(f[0], ab, ca);
  m.triangles.emplace_back(ab, f[1], bc);
  m.triangles.emplace_back(ca, bc, f[2]);
  m.triangles.emplace_back(ab, bc, ca);
}
}  // namespace

TEST(OctreeAnalysis, AreaWeightingIsInvariantToSplittingHalfThePatchUniformIsNot) {
  // A bent patch (cylinder, 30 mm radius) so that sigma is well above 0.
  test::PanelSpec spec;
  spec.size_x = spec.size_y = 20;
  spec.curvature_radius = 30;
  geometry::TriangleMesh coarse = test::makePanel(spec), fine = coarse;
  const std::size_t n = fine.triangleCount();
  for (std::size_t t = 0; t < n; ++t)
    if (fine.centroid(t).x() > 10.0f) splitInFour(fine, t);
  ASSERT_GT(fine.triangleCount(), coarse.triangleCount() * 2);
  auto a = share(coarse), b = share(fine);
  const auto area0 = run(a, Variant::TriangleArea, 0), area1 = run(b, Variant::TriangleArea, 0);
  const auto uni0 = run(a, Variant::TriangleUniform, 0), uni1 = run(b, Variant::TriangleUniform, 0);
  const float sa0 = area0.level(0)->nodes[0].sigma, sa1 = area1.level(0)->nodes[0].sigma;
  const float su0 = uni0.level(0)->nodes[0].sigma, su1 = uni1.level(0)->nodes[0].sigma;
  EXPECT_GT(sa0, 0.1f);
  EXPECT_NEAR(sa1, sa0, 1e-5f);
  EXPECT_NEAR(su0, sa0, 5e-3f);  // a regular grid: nearly equal areas, both weightings close
  EXPECT_GT(std::abs(su1 - su0), 0.01f);
}

TEST(OctreeAnalysis, ResultsDoNotDependOnTheThreadCount) {
  test::PanelSpec spec;
  spec.size_x = 200;
  spec.size_y = 200;
  spec.noise = 0.05f;
  spec.curvature_radius = 500;
  spec.bumps = {{60, 60, 25, -1.0f}, {150, 100, 15, 0.8f}};
  auto mesh = share(test::makePanel(spec));  // 80k triangles: the parallel paths run
  ASSERT_GT(mesh->triangleCount(), 1u << 16);
  for (Variant v : kAllVariants) {
    const auto r1 = run(mesh, v, 5, {7}, 1);
    for (int threads : {2, 3, 4}) {
      const auto r = run(mesh, v, 5, {7}, threads);
      ASSERT_EQ(r.levels.size(), r1.levels.size());
      for (std::size_t l = 0; l < r.levels.size(); ++l) {
        ASSERT_EQ(r.levels[l].nodes.size(), r1.levels[l].nodes.size());
        for (std::size_t j = 0; j < r.levels[l].nodes.size(); ++j) {
          const auto &x = r.levels[l].nodes[j], &y = r1.levels[l].nodes[j];
          ASSERT_EQ(x.key, y.key);
          ASSERT_EQ(x.count, y.count);
          ASSERT_EQ(x.weight, y.weight);
          ASSERT_EQ(x.mean_normal, y.mean_normal);
          ASSERT_EQ(x.sigma, y.sigma);
          if (r.levels[l].has_s) {
            ASSERT_EQ(x.s, y.s);
          }
        }
      }
      EXPECT_EQ(r.histogram.counts, r1.histogram.counts);
      EXPECT_EQ(r.threshold.bin, r1.threshold.bin);
      EXPECT_EQ(r.feature_nodes, r1.feature_nodes);
      EXPECT_EQ(r.triangle_s, r1.triangle_s);
      EXPECT_EQ(r.vertex_s, r1.vertex_s);
    }
  }
}

TEST(OctreeAnalysis, ThresholdModesSelectTheNodesTheySay) {
  test::PanelSpec spec;
  spec.size_x = spec.size_y = 100;
  spec.noise = 0.03f;
  spec.bumps = {{50, 50, 30, -1.0f}};
  auto mesh = share(test::makePanel(spec));
  auto analyse = [&](analysis::ThresholdMode mode, double value, int bin, double pct) {
    OctreeAnalysis a;
    a.setInputMesh(mesh);
    a.setAnalysisLevel(4);
    a.setThresholdMode(mode);
    a.setThresholdValue(value);
    a.setThresholdBin(bin);
    a.setThresholdPercentile(pct);
    OctreeAnalysisResult r;
    a.compute(r);
    return r;
  };
  const auto rv = analyse(analysis::ThresholdMode::Value, 0.02, 0, 0);
  const auto& nodes = rv.level(4)->nodes;
  std::size_t expected = 0;
  for (const auto& n : nodes) expected += n.s >= 0.02f;
  EXPECT_EQ(rv.feature_nodes.size(), expected);
  for (auto j : rv.feature_nodes) EXPECT_GE(nodes[j].s, 0.02f);
  EXPECT_EQ(rv.threshold.method, "value");

  const auto rb = analyse(analysis::ThresholdMode::Bin, 0, 100, 0);
  EXPECT_EQ(rb.threshold.bin, 100);
  EXPECT_NEAR(rb.threshold.value, rb.histogram.min + 99 * rb.histogram.binWidth(), 1e-9);
  std::size_t in_bins = 0;
  for (int b = 100; b <= 256; ++b) in_bins += rb.histogram.count(b);
  EXPECT_EQ(rb.feature_nodes.size(), in_bins);
  EXPECT_GT(in_bins, 0u);

  const auto rp = analyse(analysis::ThresholdMode::Percentile, 0, 0, 80);
  const double n = static_cast<double>(rp.histogram.total());
  EXPECT_EQ(rp.histogram.total(), nodes.size());
  EXPECT_LE(rp.feature_nodes.size(), 0.2 * n + 1e-9);
  EXPECT_GT(rp.feature_nodes.size(), 0u);

  const auto ra = analyse(analysis::ThresholdMode::Auto, 0, 0, 0);
  EXPECT_EQ(ra.threshold.method, analysis::kDefaultAutoMethod);
  EXPECT_EQ(ra.threshold.bin, analysis::autoThresholdBin(ra.histogram, analysis::kDefaultAutoMethod));
}

TEST(OctreeAnalysis, DerivedLevelFollowsTheSmallestSizeAndTheMeshResolution) {
  // 200 mm panel, 10 mm smallest deformation, half of it per cell: 3.125 mm cells (level 6).
  EXPECT_EQ(OctreeAnalysis::deriveLevel(200, 10, 0.5, 0.0), 6);
  EXPECT_EQ(OctreeAnalysis::deriveLevel(200, 10, 0.5, 0.5), 6);
  // A coarse mesh (1 mm edges) cannot fill 3.125 mm cells with enough triangles: level 5.
  EXPECT_EQ(OctreeAnalysis::deriveLevel(200, 10, 0.5, 1.0), 5);
  EXPECT_EQ(OctreeAnalysis::deriveLevel(800, 10, 0.5, 0.0), 8);

  test::PanelSpec spec;
  spec.size_x = spec.size_y = 100;
  spec.spacing = 0.5f;
  auto mesh = share(test::makePanel(spec));
  OctreeAnalysis a;
  a.setInputMesh(mesh);
  a.setSizeRange(10, 40);
  OctreeAnalysisResult r;
  a.compute(r);
  EXPECT_TRUE(r.level_derived);
  // Default fraction 1: the coarsest level with cells <= 10 mm, 100 / 2^4 = 6.25 mm.
  EXPECT_EQ(OctreeAnalysis::kDefaultCellFraction, 1.0);
  EXPECT_EQ(r.analysis_level, 4);
  EXPECT_LE(r.cellSize(r.analysis_level), 10.0);
}

TEST(OctreeAnalysis, BadInputThrowsInputError) {
  OctreeAnalysis a;
  OctreeAnalysisResult r;
  EXPECT_THROW(a.compute(r), InputError);
  geometry::TriangleMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  a.setInputMesh(share(m));
  EXPECT_THROW(a.compute(r), InputError);  // no triangles
  m.triangles = {{0, 1, 5}};
  a.setInputMesh(share(m));
  EXPECT_THROW(a.compute(r), InputError);
  m.triangles = {{0, 1, 2}};
  m.vertices[1].x() = std::nanf("");
  a.setInputMesh(share(m));
  EXPECT_THROW(a.compute(r), InputError);
}

TEST(OctreeAnalysis, DegenerateTrianglesCarryNoWeight) {
  geometry::TriangleMesh m = test::makeGridMesh(5, 1.0f);
  m.triangles.emplace_back(0, 0, 1);  // repeated vertex: zero area
  const auto r = run(share(m), Variant::TriangleUniform, 0);
  EXPECT_EQ(r.level(0)->nodes[0].count, 32u);
  EXPECT_NEAR(r.level(0)->nodes[0].weight, 32.0f, 1e-6f);
  EXPECT_NEAR(r.level(0)->nodes[0].sigma, 0.0f, 1e-6f);
}
