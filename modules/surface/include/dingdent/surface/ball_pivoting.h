#pragma once
// Ball-pivoting surface reconstruction (Bernardini, Mittleman, Rushmeier, Silva, Taubin 1999,
// IEEE TVCG 5(4)), dingdent's own implementation, shaped like PCL's surface reconstruction
// classes: input cloud with oriented normals, one-line setters, reconstruct().
//
// The algorithm, per radius r (radii in increasing order, each pass continuing the mesh the
// smaller ones left):
//   - a seed triangle is three unused points with normal-compatible orientation whose r-ball
//     (centre on the normals' side) holds no other point;
//   - every front edge (a directed edge of a triangle whose other side is still open) has the
//     ball pivot around it; the first point the ball touches becomes a new triangle when it is
//     unused (join) or on the front with consistently oriented open edges (glue), and when the
//     triangle's normal agrees with the three point normals;
//   - edge states: active (to pivot), boundary (the pivot found nothing usable at this radius),
//     frozen (the pivot reached a point of another slab, see below), inner (two triangles).
// Speed: a uniform hash grid whose cell is the ball's diameter (no k-d tree query per pivot),
// points reordered along the grid, flat edge/triangle arrays with per-vertex linked edge lists.
// Parallelism: for the first radius the cloud is cut into slabs along its longest axis (their
// count depends only on the data); slabs are meshed concurrently, each freezing the edges whose
// pivot reaches another slab's point; the frozen edges are then pivoted once more over the
// whole cloud, which stitches the slabs. The stitching and the larger radii grow one front over
// the whole cloud in rounds: the first-touch search of every edge queued at the start of a round
// runs in parallel, the decisions are then taken in queue order (a precomputed first touch stays
// valid unless that very point turned inner meanwhile, in which case it is searched again), so
// the mesh equals the sequential one. The result is identical for any thread count.
//
// Output: a mesh whose vertices are all input points (input order, with their normals) and
// whose triangles are wound counter-clockwise seen from the side the normals point to.
#include <cstddef>
#include <functional>
#include <memory>
#include <vector>

#include "dingdent/geometry/cloud_fwd.h"
#include "dingdent/geometry/triangle_mesh.h"

namespace pcl {
struct PolygonMesh;
}

namespace dingdent::surface {

struct BallPivotingStats {
  std::vector<double> radii;          // mm, as used, increasing
  double mean_spacing = 0.0;          // mm; given or measured, only when radius factors were used
  std::size_t slabs = 0;              // slabs of the first pass
  std::size_t seeds = 0;              // seed triangles found over all passes
  std::vector<std::size_t> triangles_per_radius;  // triangles added by each pass
  std::size_t unused_points = 0;      // finite points no triangle uses
  std::size_t skipped_points = 0;     // non-finite input points (never meshed)
  // Wall-clock seconds of the phases: spacing + grid + reorder, slabs in parallel, stitching
  // (frozen edges and remaining seeds of the first radius), the larger radii.
  double seconds_setup = 0.0, seconds_slabs = 0.0, seconds_stitch = 0.0, seconds_larger_radii = 0.0;
};

class BallPivoting {
public:
  using Ptr = std::shared_ptr<BallPivoting>;
  using ConstPtr = std::shared_ptr<const BallPivoting>;

  // Points in mm with oriented unit normals (normals are normalised here; a finite point with
  // a zero or non-finite normal is an InputError). Non-finite points are skipped.
  void setInputCloud(const CloudConstPtr& cloud) { cloud_ = cloud; }
  const CloudConstPtr& getInputCloud() const { return cloud_; }

  // Explicit ball radii in mm (sorted here). A non-empty list takes precedence over factors.
  void setRadii(std::vector<double> radii_mm) { radii_ = std::move(radii_mm); }
  const std::vector<double>& getRadii() const { return radii_; }
  // Radii as factors of the mean point spacing (used when no explicit radii are set).
  void setRadiusFactors(std::vector<double> factors) { factors_ = std::move(factors); radii_.clear(); }
  const std::vector<double>& getRadiusFactors() const { return factors_; }
  // The mean point spacing the factors multiply (mm), when it was measured already (a chain's
  // RunContext::pointSpacing(filters::kSurfaceSpacing)); 0: reconstruct() measures it,
  // filters::meanPointSpacing(cloud, filters::kSurfaceSpacing).
  void setMeanSpacing(double mm) { mean_spacing_ = mm; }
  double getMeanSpacing() const { return mean_spacing_; }

  // A triangle is accepted only when its normal makes less than this angle (degrees) with each
  // of its three point normals. 90 is Bernardini's "compatible" (positive dot product).
  void setMaxNormalAngle(double degrees) { max_normal_angle_deg_ = degrees; }
  double getMaxNormalAngle() const { return max_normal_angle_deg_; }

  // Worker threads; 0 = dingdent::threadCount()'s default (dingdent/common/parallel.h). The
  // result does not depend on it.
  void setNumberOfThreads(unsigned threads) { threads_ = threads; }
  unsigned getNumberOfThreads() const { return threads_; }

  // Called now and then during reconstruct() with the fraction (0..1) of the work done, for
  // a progress display; possibly from worker threads (one call at a time is not promised).
  void setProgressCallback(std::function<void(double)> callback) { progress_ = std::move(callback); }

  // Throws dingdent::InputError when no cloud was set, a radius or factor is not positive, or a
  // point lacks a normal. An empty cloud gives an empty mesh.
  void reconstruct(geometry::TriangleMesh& mesh);
  void reconstruct(pcl::PolygonMesh& mesh);

  // Figures of the last reconstruct().
  const BallPivotingStats& stats() const { return stats_; }

private:
  CloudConstPtr cloud_;
  std::vector<double> radii_;
  std::vector<double> factors_{1.5, 3.0};
  double mean_spacing_ = 0.0;
  double max_normal_angle_deg_ = 90.0;
  unsigned threads_ = 0;
  std::function<void(double)> progress_;
  BallPivotingStats stats_;
};

}  // namespace dingdent::surface
