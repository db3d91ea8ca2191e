#include "dingdent/synth/range_grid.h"

#include <algorithm>
#include <cmath>

namespace dingdent::synth {

void RangeGrid::resize(int w, int h) {
  width = w;
  height = h;
  const std::size_t n = static_cast<std::size_t>(w) * h;
  valid.assign(n, 0);
  points.assign(n, Eigen::Vector3d::Zero());
  ideal.assign(n, Eigen::Vector3d::Zero());
  normals.assign(n, Eigen::Vector3d::UnitZ());
  rays.assign(n, -Eigen::Vector3d::UnitZ());
  outlier.assign(n, 0);
}

std::size_t RangeGrid::validCount() const {
  return static_cast<std::size_t>(std::count(valid.begin(), valid.end(), std::uint8_t(1)));
}

namespace {

bool edgeOk(const RangeGrid& g, std::size_t a, std::size_t b, const GridMeshOptions& o) {
  if (g.footprint_per_mm <= 0.0) return true;  // exact sampling: the grid is the surface
  const Eigen::Vector3d e = g.points[b] - g.points[a];
  const double len = e.norm();
  const double range = 0.5 * ((g.points[a] - g.origin).norm() + (g.points[b] - g.origin).norm());
  const double spacing = g.footprint_per_mm * range;
  if (len > o.max_edge_spacings * spacing) return false;
  if (len > o.jump_spacings * spacing) {
    const Eigen::Vector3d ray = (0.5 * (g.points[a] + g.points[b]) - g.origin).normalized();
    const double cos_angle = std::abs(e.dot(ray)) / len;
    if (cos_angle > std::cos(o.jump_angle_deg * M_PI / 180.0)) return false;
  }
  return true;
}

}  // namespace

geometry::TriangleMesh meshFromGrid(const RangeGrid& grid, const GridMeshOptions& options,
                                    std::vector<int>* vertex_map) {
  geometry::TriangleMesh mesh;
  std::vector<int> map(grid.size(), -1);
  for (std::size_t k = 0; k < grid.size(); ++k)
    if (grid.valid[k]) {
      map[k] = static_cast<int>(mesh.vertices.size());
      mesh.vertices.push_back(grid.points[k].cast<float>());
    }

  auto addTriangle = [&](std::size_t a, std::size_t b, std::size_t c) {
    if (!edgeOk(grid, a, b, options) || !edgeOk(grid, b, c, options) || !edgeOk(grid, c, a, options)) return;
    const Eigen::Vector3d n = (grid.points[b] - grid.points[a]).cross(grid.points[c] - grid.points[a]);
    if (n.squaredNorm() <= 0.0) return;
    const Eigen::Vector3d to_scanner = grid.origin - (grid.points[a] + grid.points[b] + grid.points[c]) / 3.0;
    // Exact grids have no scanner: orient with the true normals.
    const Eigen::Vector3d reference = grid.footprint_per_mm > 0.0 ? to_scanner : grid.normals[a];
    if (n.dot(reference) >= 0.0)
      mesh.triangles.emplace_back(map[a], map[b], map[c]);
    else
      mesh.triangles.emplace_back(map[a], map[c], map[b]);
  };

  for (int j = 0; j + 1 < grid.height; ++j)
    for (int i = 0; i + 1 < grid.width; ++i) {
      const std::size_t p00 = grid.index(i, j), p10 = grid.index(i + 1, j), p01 = grid.index(i, j + 1),
                        p11 = grid.index(i + 1, j + 1);
      const bool v00 = grid.valid[p00], v10 = grid.valid[p10], v01 = grid.valid[p01], v11 = grid.valid[p11];
      const int count = v00 + v10 + v01 + v11;
      if (count == 4) {
        const double d1 = (grid.points[p00] - grid.points[p11]).squaredNorm();
        const double d2 = (grid.points[p10] - grid.points[p01]).squaredNorm();
        if (d1 <= d2) {
          addTriangle(p00, p10, p11);
          addTriangle(p00, p11, p01);
        } else {
          addTriangle(p00, p10, p01);
          addTriangle(p10, p11, p01);
        }
      } else if (count == 3) {
        std::size_t c[3];
        int n = 0;
        for (std::size_t p : {p00, p10, p11, p01})
          if (grid.valid[p]) c[n++] = p;
        addTriangle(c[0], c[1], c[2]);
      }
    }
  if (vertex_map) *vertex_map = std::move(map);
  return mesh;
}

void laplacianSmooth(geometry::TriangleMesh& mesh, int iterations, double lambda, double mu) {
  const std::size_t n = mesh.vertices.size();
  std::vector<std::vector<int>> neighbours(n);
  for (const Eigen::Vector3i& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      neighbours[a].push_back(b);
      neighbours[b].push_back(a);
    }
  for (auto& list : neighbours) {
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
  }
  std::vector<Eigen::Vector3f> next(n);
  auto pass = [&](double step) {
    for (std::size_t v = 0; v < n; ++v) {
      if (neighbours[v].empty()) {
        next[v] = mesh.vertices[v];
        continue;
      }
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      for (int u : neighbours[v]) mean += mesh.vertices[u].cast<double>();
      mean /= static_cast<double>(neighbours[v].size());
      const Eigen::Vector3d p = mesh.vertices[v].cast<double>();
      next[v] = (p + step * (mean - p)).cast<float>();
    }
    mesh.vertices.swap(next);
  };
  for (int it = 0; it < iterations; ++it) {
    pass(lambda);
    if (mu < 0.0) pass(mu);
  }
}

}  // namespace dingdent::synth
