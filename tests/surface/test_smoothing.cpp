// Laplacian / Taubin smoothing: noise goes, deformations and the panel's size stay.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "dingdent/common/error.h"
#include "dingdent/geometry/mesh_topology.h"
#include "dingdent/geometry/vertex_adjacency.h"
#include "dingdent/surface/ball_pivoting.h"
#include "dingdent/surface/laplacian_smoothing.h"
#include "dingdent/surface/smoothing_passband.h"
#include "surface_test_clouds.h"
#include "test_support.h"

namespace dingdent {
namespace {
using geometry::TriangleMesh;
using surface::LaplacianSmoothing;

// A 1 mm grid, 101 x 101, with a dent 2 mm deep (Gaussian, sigma 6 mm) at the centre and
// Gaussian noise of 0.15 mm on z.
double dentDepth(double x, double y) {
  const double dx = x - 50.0, dy = y - 50.0;
  return -2.0 * std::exp(-(dx * dx + dy * dy) / (2.0 * 36.0));
}

TriangleMesh noisyDentedGrid(unsigned seed, int n = 101) {
  TriangleMesh m = test::makeGridMesh(n, 1.0f);
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.15);
  for (auto& v : m.vertices) v.z() = float(dentDepth(v.x(), v.y()) + noise(rng));
  return m;
}

double rmsError(const TriangleMesh& m) {
  double s = 0.0;
  for (const auto& v : m.vertices) {
    const double d = v.z() - dentDepth(v.x(), v.y());
    s += d * d;
  }
  return std::sqrt(s / double(m.vertices.size()));
}

TriangleMesh smooth(const TriangleMesh& in, LaplacianSmoothing::Method method, int iterations,
                    double max_disp = 0.0, unsigned threads = 0) {
  LaplacianSmoothing s;
  s.setInputMesh(std::make_shared<TriangleMesh>(in));
  s.setMethod(method);
  s.setIterations(iterations);
  s.setMaxDisplacement(max_disp);
  s.setNumberOfThreads(threads);
  TriangleMesh out;
  s.compute(out);
  return out;
}

TEST(LaplacianSmoothing, TaubinRemovesNoiseAndKeepsTheDent) {
  const TriangleMesh in = noisyDentedGrid(3);
  const TriangleMesh out = smooth(in, LaplacianSmoothing::Method::Taubin, 10);
  EXPECT_LT(rmsError(out), 0.5 * rmsError(in));
  // The dent's centre (vertex 50, 50) keeps at least 90 % of its depth.
  const float centre = out.vertices[50 * 101 + 50].z();
  EXPECT_LT(centre, -1.8f);
  EXPECT_GT(centre, -2.2f);
  EXPECT_EQ(out.triangles, in.triangles);
  ASSERT_TRUE(out.hasVertexNormals());
  EXPECT_DOUBLE_EQ(geometry::orientationAgreement(out), 1.0);
}

TEST(LaplacianSmoothing, BorderVerticesStayByDefault) {
  const TriangleMesh in = noisyDentedGrid(4, 21);
  const TriangleMesh out = smooth(in, LaplacianSmoothing::Method::Laplacian, 20);
  std::size_t moved_inside = 0;
  for (std::size_t v = 0; v < in.vertices.size(); ++v) {
    const int i = int(v % 21), j = int(v / 21);
    const bool border = i == 0 || j == 0 || i == 20 || j == 20;
    if (border) EXPECT_EQ(out.vertices[v], in.vertices[v]) << "border vertex " << v << " moved";
    else moved_inside += out.vertices[v] != in.vertices[v] ? 1 : 0;
  }
  EXPECT_GT(moved_inside, 300u);
}

TEST(LaplacianSmoothing, TaubinDoesNotShrinkWhereLaplacianDoes) {
  // A closed sphere mesh of radius 50 with radial noise.
  const auto cloud = test::makeSphereCloud(4000, 50.0);
  surface::BallPivoting bpa;
  bpa.setInputCloud(cloud);
  TriangleMesh sphere;
  bpa.reconstruct(sphere);
  ASSERT_EQ(geometry::analyzeTopology(sphere).boundary_edges, 0u);
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, 0.3);
  for (auto& v : sphere.vertices) v *= float(1.0 + noise(rng) / 50.0);
  auto meanRadius = [](const TriangleMesh& m) {
    double s = 0.0;
    for (const auto& v : m.vertices) s += v.norm();
    return s / double(m.vertices.size());
  };
  const double lap = meanRadius(smooth(sphere, LaplacianSmoothing::Method::Laplacian, 30));
  const double taubin = meanRadius(smooth(sphere, LaplacianSmoothing::Method::Taubin, 30));
  EXPECT_LT(lap, 49.6);
  EXPECT_NEAR(taubin, 50.0, 0.15);
}

TEST(LaplacianSmoothing, DisplacementCapHolds) {
  const TriangleMesh in = noisyDentedGrid(6, 41);
  const TriangleMesh out = smooth(in, LaplacianSmoothing::Method::Laplacian, 50, 0.1);
  double worst = 0.0;
  for (std::size_t v = 0; v < in.vertices.size(); ++v)
    worst = std::max(worst, double((out.vertices[v] - in.vertices[v]).norm()));
  EXPECT_LE(worst, 0.1 + 1e-5);
  EXPECT_GT(worst, 0.05);
}

TEST(LaplacianSmoothing, ResultDoesNotDependOnThreadCount) {
  const TriangleMesh in = noisyDentedGrid(8, 201);
  const TriangleMesh a = smooth(in, LaplacianSmoothing::Method::Taubin, 5, 0.0, 1);
  const TriangleMesh b = smooth(in, LaplacianSmoothing::Method::Taubin, 5, 0.0, 2);
  EXPECT_TRUE(a.vertices == b.vertices);
}

TEST(LaplacianSmoothing, ASharedAdjacencyGivesTheSameMesh) {
  // With holes (border vertices stay) and an isolated vertex (keeps its normal).
  TriangleMesh in = noisyDentedGrid(9, 81);
  in.triangles.erase(in.triangles.begin() + 3000, in.triangles.begin() + 3100);
  in.vertices.emplace_back(1.0f, 2.0f, 3.0f);
  in.vertex_normals.assign(in.vertices.size(), Eigen::Vector3f::UnitZ());
  const auto mesh = std::make_shared<TriangleMesh>(in);
  auto run = [&](bool shared) {
    LaplacianSmoothing s;
    s.setInputMesh(mesh);
    s.setIterations(4);
    if (shared) s.setAdjacency(std::make_shared<const geometry::VertexAdjacency>(geometry::buildVertexAdjacency(*mesh)));
    TriangleMesh out;
    s.compute(out);
    return out;
  };
  const TriangleMesh a = run(false), b = run(true);
  EXPECT_TRUE(a.vertices == b.vertices);
  EXPECT_TRUE(a.vertex_normals == b.vertex_normals);
  EXPECT_TRUE(a.triangles == b.triangles);
}

TEST(LaplacianSmoothing, BadSettingsAreInputErrors) {
  LaplacianSmoothing s;
  TriangleMesh out;
  EXPECT_THROW(s.compute(out), InputError);
  s.setInputMesh(std::make_shared<TriangleMesh>(test::makeGridMesh(3, 1.0f)));
  s.setMu(0.2);
  EXPECT_THROW(s.compute(out), InputError);
  s.setMu(-0.53);
  s.setLambda(0.0);
  EXPECT_THROW(s.compute(out), InputError);
  s.setLambda(0.5);
  s.setIterations(-1);
  EXPECT_THROW(s.compute(out), InputError);
  s.setIterations(0);
  EXPECT_NO_THROW(s.compute(out));
  auto broken = std::make_shared<TriangleMesh>(test::makeGridMesh(3, 1.0f));
  broken->triangles.emplace_back(0, 1, 99);
  s.setInputMesh(broken);
  EXPECT_THROW(s.compute(out), InputError);
}

// A cosine bell of diameter `d` and height 1 on an n x n grid of spacing h, centred.
TriangleMesh bellGrid(int n, float h, double d) {
  TriangleMesh m = test::makeGridMesh(n, h);
  const double c = 0.5 * (n - 1) * h;
  for (auto& v : m.vertices) {
    const double r = std::hypot(v.x() - c, v.y() - c);
    v.z() = r < 0.5 * d ? float(0.5 * (1.0 + std::cos(2.0 * M_PI * r / d))) : 0.0f;
  }
  return m;
}

double apexHeight(const TriangleMesh& m) {
  double top = -1e9;
  for (const auto& v : m.vertices) top = std::max(top, double(v.z()));
  return top;
}

// The pass band the laplacian stage relies on: a bell ten samples across keeps its height
// through Taubin's five iterations, one 2.5 samples across (a 10 mm ding at 4 mm) does not,
// and the prediction says which is which.
TEST(SmoothingPassband, PredictsWhichBellsSurvive) {
  const double d = 10.0;
  for (const float h : {1.0f, 4.0f}) {
    const TriangleMesh in = bellGrid(h < 2.0f ? 41 : 21, h, d);
    const double measured = apexHeight(smooth(in, LaplacianSmoothing::Method::Taubin, 5));
    const double predicted = surface::smoothingGain(true, 0.5, -0.53, 5, d, h);
    if (h < 2.0f) {
      EXPECT_GT(predicted, 0.95);
      EXPECT_GT(measured, 0.9);
      EXPECT_EQ(surface::iterationsKeeping(0.9, true, 0.5, -0.53, 5, d, h), 5);
    } else {
      EXPECT_LT(predicted, 0.5);
      EXPECT_LT(measured, 0.6);
      EXPECT_EQ(surface::iterationsKeeping(0.9, true, 0.5, -0.53, 5, d, h), 0);
    }
  }
  // The frequency of a wave: 0 on a flat panel, rising with the edge, J0's first minimum at most.
  EXPECT_NEAR(surface::umbrellaFrequency(1e9, 1.0), 0.0, 1e-9);
  EXPECT_LT(surface::umbrellaFrequency(10.0, 1.0), surface::umbrellaFrequency(10.0, 2.0));
  EXPECT_LT(surface::umbrellaFrequency(1.0, 0.6), 1.41);
  // The plain Laplacian shrinks more than Taubin's pair; asking for no floor keeps every iteration.
  EXPECT_LT(surface::smoothingGain(false, 0.5, 0.0, 5, d, 2.0), surface::smoothingGain(true, 0.5, -0.53, 5, d, 2.0));
  EXPECT_EQ(surface::iterationsKeeping(0.0, true, 0.5, -0.53, 7, d, 4.0), 7);
  const int some = surface::iterationsKeeping(0.9, true, 0.5, -0.53, 50, d, 2.0);
  EXPECT_GT(some, 0);
  EXPECT_LT(some, 50);
  EXPECT_GE(surface::smoothingGain(true, 0.5, -0.53, some, d, 2.0), 0.9);
  EXPECT_LT(surface::smoothingGain(true, 0.5, -0.53, some + 1, d, 2.0), 0.9);
}

}  // namespace
}  // namespace dingdent
