#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "dingdent/geometry/mesh_topology.h"
#include "dingdent/synth/exact_sampler.h"
#include "dingdent/synth/range_grid.h"
#include "dingdent/synth/scanner_model.h"

using namespace dingdent::synth;
using dingdent::geometry::TriangleMesh;

namespace {

// A 30 mm step (raised for y > 0) seen from the raised side: the wall is hidden and the
// scan jumps from its top edge to the shadowed floor.
RangeGrid stepScan() {
  DesignFeature step;
  step.type = FeatureType::Step;
  step.point = {0, 0};
  step.height_mm = 30;
  step.width_mm = 0.5;
  PanelOutline o;
  o.size_mm = {100, 100};
  const PanelSurface s(PanelShape{}, o, {step}, {});
  ScannerParams p;
  p.viewpoint = {0, 300, 400};
  p.look_at = Eigen::Vector3d(0, 0, 0);
  p.spacing_mm = 1.0;
  ScannerModel m;
  m.setParams(p);
  return m.scan(s, 1);
}

double zSpan(const TriangleMesh& m, std::size_t t) {
  const auto& f = m.triangles[t];
  const float a = m.vertices[f[0]].z(), b = m.vertices[f[1]].z(), c = m.vertices[f[2]].z();
  return std::max({a, b, c}) - std::min({a, b, c});
}

}  // namespace

TEST(MeshFromGrid, NoTrianglesAcrossADepthJump) {
  const RangeGrid g = stepScan();
  const TriangleMesh mesh = meshFromGrid(g);
  ASSERT_GT(mesh.triangleCount(), 5000u);
  for (std::size_t t = 0; t < mesh.triangleCount(); ++t) ASSERT_LT(zSpan(mesh, t), 10.0) << "triangle " << t;

  // The check is what keeps them out: without it the jump is bridged.
  GridMeshOptions none;
  none.jump_spacings = 1e9;
  none.max_edge_spacings = 1e9;
  const TriangleMesh bridged = meshFromGrid(g, none);
  std::size_t bridging = 0;
  for (std::size_t t = 0; t < bridged.triangleCount(); ++t) bridging += zSpan(bridged, t) > 10.0;
  EXPECT_GT(bridging, 50u);
}

TEST(MeshFromGrid, TrianglesFaceTheScannerAndTheMeshIsManifold) {
  const RangeGrid g = stepScan();
  const TriangleMesh mesh = meshFromGrid(g);
  for (std::size_t t = 0; t < mesh.triangleCount(); ++t) {
    const Eigen::Vector3d n = mesh.faceNormalScaled(t).cast<double>();
    const Eigen::Vector3d to_scanner = g.origin - mesh.centroid(t).cast<double>();
    ASSERT_GT(n.dot(to_scanner), 0.0);
  }
  const auto topo = dingdent::geometry::analyzeTopology(mesh);
  EXPECT_EQ(topo.non_manifold_edges, 0u);
  EXPECT_EQ(topo.inconsistent_edges, 0u);
  EXPECT_EQ(topo.vertices, mesh.vertexCount());
}

TEST(MeshFromGrid, ExactGridIsAFullTriangulationWoundOutward) {
  PanelOutline o;
  o.size_mm = {20, 10};
  const PanelSurface s(PanelShape{}, o, {}, {});
  ExactSampler sampler;
  sampler.setSpacing(1.0);
  const RangeGrid g = sampler.sample(s);
  EXPECT_EQ(g.width, 21);
  EXPECT_EQ(g.height, 11);
  const TriangleMesh mesh = meshFromGrid(g);
  EXPECT_EQ(mesh.triangleCount(), 2u * 20 * 10);
  for (std::size_t t = 0; t < mesh.triangleCount(); ++t) ASSERT_GT(mesh.faceNormalScaled(t).z(), 0.0f);
}

TEST(LaplacianSmooth, ReducesNoiseOnAFlatPatch) {
  PanelOutline o;
  o.size_mm = {100, 100};
  const PanelSurface s(PanelShape{}, o, {}, {});
  ScannerParams p;
  p.viewpoint = {0, 0, 400};
  p.spacing_mm = 1.0;
  p.noise_sigma_mm = 0.2;
  ScannerModel m;
  m.setParams(p);
  TriangleMesh mesh = meshFromGrid(m.scan(s, 4));
  auto rms = [](const TriangleMesh& mm) {
    double sum = 0;
    std::size_t n = 0;
    for (const auto& v : mm.vertices)
      if (std::abs(v.x()) < 40 && std::abs(v.y()) < 40) {
        sum += v.z() * v.z();
        ++n;
      }
    return std::sqrt(sum / n);
  };
  const double before = rms(mesh);
  EXPECT_NEAR(before, 0.2, 0.02);
  laplacianSmooth(mesh, 5, 0.5);
  EXPECT_LT(rms(mesh), 0.5 * before);
}
