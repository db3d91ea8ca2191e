#include "dingdent/surface/laplacian_smoothing.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "dingdent/common/error.h"
#include "dingdent/geometry/pcl_conversion.h"

namespace dingdent::surface {
namespace {
// Undirected edge neighbours per vertex (CSR), and which vertices lie on a boundary edge.
struct Adjacency {
  std::vector<std::uint32_t> start, nbr;
  std::vector<std::uint8_t> boundary;
};

Adjacency buildAdjacency(const geometry::TriangleMesh& mesh) {
  const std::size_t n = mesh.vertices.size();
  std::vector<std::uint64_t> edges;  // (lo << 32 | hi), one per triangle side
  edges.reserve(mesh.triangles.size() * 3);
  for (const auto& f : mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      const auto a = static_cast<std::uint32_t>(f[k]), b = static_cast<std::uint32_t>(f[(k + 1) % 3]);
      if (a == b) continue;
      edges.push_back((std::uint64_t(std::min(a, b)) << 32) | std::max(a, b));
    }
  std::sort(edges.begin(), edges.end());
  Adjacency adj;
  adj.boundary.assign(n, 0);
  std::vector<std::uint32_t> degree(n, 0);
  std::vector<std::uint64_t> unique;
  unique.reserve(edges.size() / 2 + 1);
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    while (j < edges.size() && edges[j] == edges[i]) ++j;
    const auto a = static_cast<std::uint32_t>(edges[i] >> 32), b = static_cast<std::uint32_t>(edges[i] & 0xffffffffu);
    if (j - i == 1) adj.boundary[a] = adj.boundary[b] = 1;
    ++degree[a];
    ++degree[b];
    unique.push_back(edges[i]);
    i = j;
  }
  adj.start.assign(n + 1, 0);
  for (std::size_t v = 0; v < n; ++v) adj.start[v + 1] = adj.start[v] + degree[v];
  adj.nbr.resize(adj.start[n]);
  std::vector<std::uint32_t> fill(adj.start.begin(), adj.start.end() - 1);
  for (std::uint64_t e : unique) {
    const auto a = static_cast<std::uint32_t>(e >> 32), b = static_cast<std::uint32_t>(e & 0xffffffffu);
    adj.nbr[fill[a]++] = b;
    adj.nbr[fill[b]++] = a;
  }
  return adj;
}
}  // namespace

void LaplacianSmoothing::compute(geometry::TriangleMesh& output) {
  if (!mesh_) throw InputError("laplacian smoothing", "no input mesh was set");
  if (iterations_ < 0) throw InputError("laplacian smoothing", "iterations must not be negative");
  if (!(lambda_ > 0.0 && lambda_ <= 1.0)) throw InputError("laplacian smoothing", "lambda must be in (0, 1]");
  if (method_ == Method::Taubin && !(mu_ < -lambda_))
    throw InputError("laplacian smoothing", "Taubin's mu must be negative with |mu| > lambda (e.g. lambda 0.5, mu -0.53)");
  if (!(max_displacement_ >= 0.0)) throw InputError("laplacian smoothing", "max displacement must not be negative");
#ifdef _OPENMP
  const int threads = threads_ == 0 ? omp_get_max_threads() : static_cast<int>(threads_);
#else
  const int threads = 1;
#endif
  const geometry::TriangleMesh& in = *mesh_;
  const std::size_t n = in.vertices.size();
  for (const auto& f : in.triangles)
    for (int k = 0; k < 3; ++k)
      if (f[k] < 0 || static_cast<std::size_t>(f[k]) >= n)
        throw InputError("laplacian smoothing", "a triangle uses vertex " + std::to_string(f[k]) + " of " + std::to_string(n));
  const Adjacency adj = buildAdjacency(in);

  std::vector<Eigen::Vector3d> cur(n), next(n);
  for (std::size_t v = 0; v < n; ++v) cur[v] = in.vertices[v].cast<double>();
  const double cap2 = max_displacement_ * max_displacement_;
  auto step = [&](double w) {
#pragma omp parallel for num_threads(threads) schedule(static) if (n > 20000)
    for (std::int64_t iv = 0; iv < static_cast<std::int64_t>(n); ++iv) {
      const auto v = static_cast<std::size_t>(iv);
      const std::uint32_t s = adj.start[v], e = adj.start[v + 1];
      if (s == e || (keep_boundary_ && adj.boundary[v])) {
        next[v] = cur[v];
        continue;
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
    }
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
