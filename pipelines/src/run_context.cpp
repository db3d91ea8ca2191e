#include "dingdent/pipeline/run_context.h"

#include "dingdent/common/progress.h"

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cstring>
#include <string>

#include "dingdent/common/error.h"
#include "dingdent/filters/point_spacing.h"
#include "dingdent/geometry/vertex_adjacency.h"

namespace dingdent::pipeline {

void RunContext::reportProgress(double fraction) const { progress::stageFraction(fraction); }

DataSet ChainData::available() const {
  DataSet set = 0;
  if (cloud && !cloud->empty()) {
    set |= bits(DataKind::Points);
    if (has_normals) set |= bits(DataKind::Normals);
  }
  if (mesh && !mesh->triangles.empty()) set |= bits(DataKind::Mesh);
  if (analysis) set |= bits(DataKind::Analysis);
  if (segments) set |= bits(DataKind::Segments);
  if (deformations) set |= bits(DataKind::Deformations);
  return set;
}

double RunContext::pointSpacing(const filters::PointSpacingSettings& settings) {
  if (!data.cloud) return 0.0;
  if (spacings_of_.lock() != data.cloud) {
    spacings_.clear();
    spacings_of_ = data.cloud;
  }
  for (const auto& s : spacings_)
    if (s.settings == settings) return s.mm;
  spacings_.push_back({settings, filters::meanPointSpacing(*data.cloud, settings)});
  return spacings_.back().mm;
}

std::shared_ptr<const geometry::VertexAdjacency> RunContext::vertexAdjacency() {
  if (!data.mesh) return nullptr;
  if (!data.adjacency || data.adjacency_of.lock() != data.mesh) {
    const std::size_t n = data.mesh->vertices.size();
    for (const auto& f : data.mesh->triangles)
      for (int k = 0; k < 3; ++k)
        if (f[k] < 0 || static_cast<std::size_t>(f[k]) >= n)
          throw InputError("", "a triangle uses vertex " + std::to_string(f[k]) + " of " + std::to_string(n));
    data.adjacency = std::make_shared<const geometry::VertexAdjacency>(geometry::buildVertexAdjacency(*data.mesh));
    data.adjacency_of = data.mesh;
  }
  return data.adjacency;
}

void RunContext::keepAdjacencyIfSameTriangles(const geometry::TriangleMesh::ConstPtr& before) {
  if (!before || !data.mesh || before == data.mesh || !data.adjacency || data.adjacency_of.lock() != before) return;
  const auto& a = before->triangles;
  const auto& b = data.mesh->triangles;
  static_assert(sizeof(Eigen::Vector3i) == 3 * sizeof(int), "triangles are packed");
  if (a.size() == b.size() && before->vertices.size() == data.mesh->vertices.size() &&
      (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(Eigen::Vector3i)) == 0))
    data.adjacency_of = data.mesh;
}

}  // namespace dingdent::pipeline
