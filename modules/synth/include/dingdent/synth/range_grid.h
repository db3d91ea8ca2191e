#pragma once
// What a scanner returns: an organised grid of rays (row-major, width x height), each with
// a measured point or nothing. Meshing follows the grid, never across a depth jump.
#include <Eigen/Core>

#include <cstdint>
#include <vector>

#include "dingdent/geometry/cloud_fwd.h"
#include "dingdent/geometry/triangle_mesh.h"

namespace dingdent::synth {

struct RangeGrid {
  int width = 0;
  int height = 0;
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  // the scanner's viewpoint
  std::vector<std::uint8_t> valid;      // 1 where the ray returned a point
  std::vector<Eigen::Vector3d> points;  // measured (noisy) points
  std::vector<Eigen::Vector3d> ideal;   // the true surface point on the same ray (before noise)
  std::vector<Eigen::Vector3d> normals; // true surface normal there (unit, toward the outside)
  std::vector<Eigen::Vector3d> rays;    // unit ray directions
  std::vector<std::uint8_t> outlier;    // 1 for the points the scanner model made outliers
  double footprint_per_mm = 0.0;        // ray spacing (mm) per mm of range; 0 for exact grids
  // Where the scanner model put its random holes and sparse patches (panel x-y, mm).
  struct Region {
    Eigen::Vector2d center;
    double radius;
  };
  std::vector<Region> holes, sparse_patches;

  void resize(int w, int h);
  std::size_t size() const { return valid.size(); }
  std::size_t index(int i, int j) const { return static_cast<std::size_t>(j) * width + i; }
  std::size_t validCount() const;
};

struct GridMeshOptions {
  // An edge is a depth jump when it is longer than this many ray spacings at its range and
  // runs within jump_angle_deg of the viewing ray (a surface seen edge-on), or when it is
  // longer than max_edge_spacings ray spacings at all.
  double jump_spacings = 2.5;
  double jump_angle_deg = 6.0;
  double max_edge_spacings = 15.0;
};

// Two triangles per grid cell with four points (split along the shorter diagonal), one
// where three; wound counter-clockwise seen from the scanner. Vertices are the valid points
// in grid order; vertex_map (optional) receives each grid cell's vertex index or -1.
geometry::TriangleMesh meshFromGrid(const RangeGrid& grid, const GridMeshOptions& options = {},
                                    std::vector<int>* vertex_map = nullptr);

// Uniform Laplacian smoothing of a mesh's vertices (umbrella operator over edge
// neighbours), `iterations` times with step lambda; Taubin's shrink-free variant when mu < 0.
void laplacianSmooth(geometry::TriangleMesh& mesh, int iterations, double lambda, double mu = 0.0);

}  // namespace dingdent::synth
