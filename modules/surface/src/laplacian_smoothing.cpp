#include "dingdent/surface/laplacian_smoothing.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>


#include "dingdent/common/error.h"
#include "dingdent/geometry/pcl_conversion.h"
#include "dingdent/geometry/vertex_adjacency.h"
#include "dingdent/common/parallel.h"

namespace dingdent::surface {

void LaplacianSmoothing::compute(geometry::TriangleMesh& output) {
  if (!mesh_) throw InputError("laplacian smoothing", "no input mesh was set");
  if (iterations_ < 0) throw InputError("laplacian smoothing", "iterations must not be negative");
  if (!(lambda_ > 0.0 && lambda_ <= 1.0)) throw InputError("laplacian smoothing", "lambda must be in (0, 1]");
  if (method_ == Method::Taubin && !(mu_ < -lambda_))
    throw InputError("laplacian smoothing", "Taubin's mu must be negative with |mu| > lambda (e.g. lambda 0.5, mu -0.53)");
  if (!(max_displacement_ >= 0.0)) throw InputError("laplacian smoothing", "max displacement must not be negative");
  const ParallelLoops par(static_cast<int>(threads_));
  const geometry::TriangleMesh& in = *mesh_;
  const std::size_t n = in.vertices.size();
  for (const auto& f : in.triangles)
    for (int k = 0; k < 3; ++k)
      if (f[k] < 0 || static_cast<std::size_t>(f[k]) >= n)
        throw InputError("laplacian smoothing", "a triangle uses vertex " + std::to_string(f[k]) + " of " + std::to_string(n));
  geometry::VertexAdjacency built;
  const bool shared = adjacency_ && adjacency_->start.size() == n + 1;
  if (!shared) built = geometry::buildVertexAdjacency(in);
  const geometry::VertexAdjacency& adj = shared ? *adjacency_ : built;

  std::vector<Eigen::Vector3d> cur(n), next(n);
  for (std::size_t v = 0; v < n; ++v) cur[v] = in.vertices[v].cast<double>();
  const double cap2 = max_displacement_ * max_displacement_;
  auto step = [&](double w) {
    par.forEach(static_cast<std::int64_t>(n), 8192, [&](std::int64_t iv) {
      const auto v = static_cast<std::size_t>(iv);
      const std::uint32_t s = adj.start[v], e = adj.start[v + 1];
      if (s == e || (keep_boundary_ && adj.boundary[v])) {
        next[v] = cur[v];
        return;
      }
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      for (std::uint32_t k = s; k < e; ++k) mean += cur[adj.nbr[k]];
      mean /= double(e - s);
      Eigen::Vector3d p = cur[v] + w * (mean - cur[v]);
      if (cap2 > 0.0) {
        const Eigen::Vector3d origin = in.vertices[v].cast<double>();
        const Eigen::Vector3d d = p - origin;
        const double d2 = d.squaredNorm();
        if (d2 > cap2) p = origin + d * (max_displacement_ / std::sqrt(d2));
      }
      next[v] = p;
    });
    cur.swap(next);
  };
  for (int it = 0; it < iterations_; ++it) {
    step(lambda_);
    if (method_ == Method::Taubin) step(mu_);
  }

  geometry::TriangleMesh out;
  out.triangles = in.triangles;
  out.vertices.resize(n);
  for (std::size_t v = 0; v < n; ++v) out.vertices[v] = cur[v].cast<float>();
  geometry::computeVertexNormalsFromFaces(out);
  if (in.hasVertexNormals())  // isolated vertices keep the normal they came with
    for (std::size_t v = 0; v < n; ++v)
      if (adj.start[v] == adj.start[v + 1]) out.vertex_normals[v] = in.vertex_normals[v];
  output = std::move(out);
}

}  // namespace dingdent::surface
