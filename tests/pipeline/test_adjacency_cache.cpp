// The vertex adjacency is built once per set of triangles and shared between stages
// (RunContext::vertexAdjacency): kept across a stage that only moves vertices, rebuilt when a
// stage changes the triangles.
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "dingdent/common/error.h"
#include "dingdent/geometry/vertex_adjacency.h"
#include "dingdent/pipeline/chain.h"
#include "dingdent/pipeline/chain_runner.h"
#include "test_support.h"

using namespace dingdent;
using namespace dingdent::pipeline;

namespace {

geometry::TriangleMesh gridMesh(int n) { return test::makeGridMesh(n, 1.0f); }

bool sameAdjacency(const geometry::VertexAdjacency& a, const geometry::VertexAdjacency& b) {
  return a.start == b.start && a.nbr == b.nbr && a.boundary == b.boundary;
}

// What each "analysis.ask" stage was handed.
std::vector<std::shared_ptr<const geometry::VertexAdjacency>>& asked() {
  static std::vector<std::shared_ptr<const geometry::VertexAdjacency>> a;
  return a;
}

template <class F>
void addStage(StageRegistry& r, const std::string& type, DataSet needs, DataSet produces, F body) {
  StageInfo info;
  info.type = type;
  info.summary = "test " + type;
  info.needs = needs;
  info.produces = produces;
  info.create = [body](const Parameters&) -> std::unique_ptr<Stage> {
    struct S : Stage {
      F f;
      explicit S(F g) : f(g) {}
      void run(RunContext& c) override { f(c); }
    };
    return std::make_unique<S>(body);
  };
  r.add(std::move(info));
}

StageRegistry registry() {
  StageRegistry r;
  const DataSet mesh = bits(DataKind::Mesh);
  addStage(r, "surface.grid", 0, mesh, [](RunContext& c) { c.data.mesh = std::make_shared<geometry::TriangleMesh>(gridMesh(6)); });
  addStage(r, "analysis.ask", mesh, bits(DataKind::Analysis), [](RunContext& c) { asked().push_back(c.vertexAdjacency()); });
  // As surface.laplacian: a new mesh, the vertices moved, the same triangles.
  addStage(r, "surface.move", mesh, mesh, [](RunContext& c) {
    auto m = std::make_shared<geometry::TriangleMesh>(*c.data.mesh);
    for (auto& v : m->vertices) v.z() += 0.1f * v.x();
    c.data.mesh = m;
  });
  // As many triangles as before, one of them different.
  addStage(r, "surface.swap", mesh, mesh, [](RunContext& c) {
    auto m = std::make_shared<geometry::TriangleMesh>(*c.data.mesh);
    m->triangles[3] = Eigen::Vector3i(m->triangles[3][0], m->triangles[3][1], 35);
    c.data.mesh = m;
  });
  // Fewer triangles.
  addStage(r, "surface.cut", mesh, mesh, [](RunContext& c) {
    auto m = std::make_shared<geometry::TriangleMesh>(*c.data.mesh);
    m->triangles.resize(m->triangles.size() / 2);
    c.data.mesh = m;
  });
  return r;
}

}  // namespace

TEST(SharedAdjacency, BuiltOnceKeptAcrossMovedVerticesRebuiltForNewTriangles) {
  const auto reg = registry();
  const Chain chain = loadChainText(
      "- type: surface.grid\n- type: analysis.ask\n- type: analysis.ask\n- type: surface.move\n- type: analysis.ask\n"
      "- type: surface.swap\n- type: analysis.ask\n- type: surface.cut\n- type: analysis.ask\n- type: analysis.ask\n",
      "c.yaml", reg);
  RunContext context;
  context.input_path = "scan.ply";
  asked().clear();
  runChain(chain, context, false);
  ASSERT_EQ(asked().size(), 6u);
  for (const auto& a : asked()) ASSERT_TRUE(a);
  EXPECT_EQ(asked()[1], asked()[0]);  // the same mesh: the same object
  EXPECT_EQ(asked()[2], asked()[0]);  // vertices moved, triangles kept
  EXPECT_NE(asked()[3], asked()[2]);  // one triangle changed
  EXPECT_FALSE(sameAdjacency(*asked()[3], *asked()[2]));
  EXPECT_NE(asked()[4], asked()[3]);  // triangles dropped
  EXPECT_EQ(asked()[5], asked()[4]);
  // Each is what building it for the mesh of the moment gives.
  geometry::TriangleMesh m = gridMesh(6);
  EXPECT_TRUE(sameAdjacency(*asked()[0], geometry::buildVertexAdjacency(m)));
  m.triangles[3] = Eigen::Vector3i(m.triangles[3][0], m.triangles[3][1], 35);
  EXPECT_TRUE(sameAdjacency(*asked()[3], geometry::buildVertexAdjacency(m)));
  m.triangles.resize(m.triangles.size() / 2);
  EXPECT_TRUE(sameAdjacency(*asked()[4], geometry::buildVertexAdjacency(m)));
  EXPECT_TRUE(sameAdjacency(*context.vertexAdjacency(), geometry::buildVertexAdjacency(*context.data.mesh)));
}

TEST(SharedAdjacency, ReplacedMeshWithoutTheRunnerIsRebuiltAndBadIndicesAreAnInputError) {
  RunContext context;
  EXPECT_EQ(context.vertexAdjacency(), nullptr);  // no mesh
  context.data.mesh = std::make_shared<geometry::TriangleMesh>(gridMesh(4));
  const auto first = context.vertexAdjacency();
  EXPECT_EQ(context.vertexAdjacency(), first);
  // A stage that sets a new mesh (even an identical one) outside the runner gets a new build.
  context.data.mesh = std::make_shared<geometry::TriangleMesh>(gridMesh(4));
  const auto second = context.vertexAdjacency();
  EXPECT_NE(second, first);
  EXPECT_TRUE(sameAdjacency(*second, *first));
  auto broken = std::make_shared<geometry::TriangleMesh>(gridMesh(4));
  broken->triangles[0][2] = 99;
  context.data.mesh = broken;
  EXPECT_THROW(context.vertexAdjacency(), InputError);
}
