// DisplayMesh: what report.html's 3D view carries. Small meshes pass whole; big ones are
// clustered under the triangle budget without collapsing; positions and the scalar survive
// 16-bit quantisation within one step.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "dingdent/viz/display_mesh.h"
#include "test_support.h"

namespace dingdent::test {
namespace {

// The scalar is the x coordinate: after clustering, each kept vertex must still carry its own.
std::vector<float> xOf(const geometry::TriangleMesh& mesh) {
  std::vector<float> x;
  for (const auto& v : mesh.vertices) x.push_back(v.x());
  return x;
}

TEST(DisplayMesh, ASmallMeshPassesWholeQuantisedWithinOneStep) {
  auto mesh = std::make_shared<geometry::TriangleMesh>(makeGridMesh(21, 1.5f));
  viz::DisplayMeshBuilder builder;
  builder.setInputMesh(mesh);
  builder.setVertexScalar(xOf(*mesh));
  viz::DisplayMesh out;
  builder.compute(out);
  EXPECT_FALSE(out.reduced);
  ASSERT_EQ(out.vertexCount(), mesh->vertexCount());
  ASSERT_EQ(out.triangleCount(), mesh->triangleCount());
  const Eigen::Vector3f step = (out.max - out.min) / 65535.0f;
  for (std::size_t i = 0; i < mesh->vertexCount(); ++i) {
    EXPECT_LE(((out.position(i) - mesh->vertices[i]).cwiseAbs() - step).maxCoeff(), 1e-4f) << i;
    EXPECT_NEAR(out.scalarAt(i), mesh->vertices[i].x(), (out.scalar_max - out.scalar_min) / 65535.0f + 1e-4f);
  }
  for (std::size_t t = 0; t < mesh->triangleCount(); ++t)
    for (int k = 0; k < 3; ++k) EXPECT_EQ(out.triangles[3 * t + k], static_cast<std::uint32_t>(mesh->triangles[t][k]));
}

TEST(DisplayMesh, ABigMeshIsClusteredUnderTheBudgetKeepingItsShapeAndScalar) {
  auto mesh = std::make_shared<geometry::TriangleMesh>(makeGridMesh(301, 0.5f));  // 180 000 triangles, 150 mm
  for (auto& v : mesh->vertices) v.z() = 0.002f * v.x() * v.x();                   // curved, not flat
  viz::DisplayMeshBuilder builder;
  builder.setInputMesh(mesh);
  builder.setVertexScalar(xOf(*mesh));
  builder.setMaxTriangles(20000);
  viz::DisplayMesh out;
  builder.compute(out);
  EXPECT_TRUE(out.reduced);
  EXPECT_EQ(out.source_triangles, 180000u);
  EXPECT_LE(out.triangleCount(), 20000u);
  EXPECT_GE(out.triangleCount(), 8000u) << "clustered far coarser than the budget needs";
  for (std::uint32_t index : out.triangles) ASSERT_LT(index, out.vertexCount());
  // The bounds of the panel are kept (clustering uses input vertices), to a cell or so.
  EXPECT_NEAR(out.min.x(), 0.0f, 2.0f);
  EXPECT_NEAR(out.max.x(), 150.0f, 2.0f);
  EXPECT_NEAR(out.max.z(), 0.002f * 150 * 150, 0.6f * 2.0f);  // slope 0.6 at the edge
  for (std::size_t i = 0; i < out.vertexCount(); ++i) {
    const Eigen::Vector3f p = out.position(i);
    ASSERT_NEAR(p.z(), 0.002f * p.x() * p.x(), 0.01f) << "vertex " << i << " is not on the surface";
    ASSERT_NEAR(out.scalarAt(i), p.x(), 0.01f) << "vertex " << i << " carries another vertex's scalar";
  }
}

TEST(DisplayMesh, RejectsNoMeshAndAScalarOfTheWrongLength) {
  viz::DisplayMeshBuilder builder;
  viz::DisplayMesh out;
  EXPECT_THROW(builder.compute(out), std::invalid_argument);
  builder.setInputMesh(std::make_shared<geometry::TriangleMesh>(makeGridMesh(5, 1.0f)));
  builder.setVertexScalar({1.0f, 2.0f});
  EXPECT_THROW(builder.compute(out), std::invalid_argument);
}

}  // namespace
}  // namespace dingdent::test
