#include "dingdent/surface/ball_pivoting.h"

#include <pcl/PolygonMesh.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <functional>
#include <cstdint>
#include <limits>
#include <sstream>
#include <string>

#include "dingdent/common/error.h"
#include "dingdent/common/log.h"
#include "dingdent/geometry/pcl_conversion.h"
#include "dingdent/common/parallel.h"
#include "dingdent/filters/point_spacing.h"
#include "pivoting_front.h"
#include "spatial_grid.h"

namespace dingdent::surface {
namespace {

// Valid (finite) points of the cloud, copied as floats; throws for a finite point whose
// normal is missing.
struct Points {
  std::vector<float> pos, nrm;
  std::vector<std::uint32_t> source;  // index in the input cloud
  Bounds bounds;
};

Points collectPoints(const Cloud& cloud, bool need_normals) {
  Points pts;
  pts.pos.reserve(3 * cloud.size());
  if (need_normals) pts.nrm.reserve(3 * cloud.size());
  pts.source.reserve(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const pcl::PointNormal& p = cloud[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
    if (need_normals) {
      const double l = std::sqrt(double(p.normal_x) * p.normal_x + double(p.normal_y) * p.normal_y +
                                 double(p.normal_z) * p.normal_z);
      if (!std::isfinite(l) || l < 1e-6) {
        throw InputError("ball pivoting", "point " + std::to_string(i) +
                                              " has no normal (zero or not finite); estimate oriented normals first");
      }
      pts.nrm.push_back(float(p.normal_x / l));
      pts.nrm.push_back(float(p.normal_y / l));
      pts.nrm.push_back(float(p.normal_z / l));
    }
    pts.pos.push_back(p.x);
    pts.pos.push_back(p.y);
    pts.pos.push_back(p.z);
    pts.source.push_back(static_cast<std::uint32_t>(i));
    pts.bounds.add(&pts.pos[pts.pos.size() - 3]);
  }
  return pts;
}

// Internal order: sorted along the first radius's grid, so neighbours sit close in memory
// and every slab is a contiguous index range.
void sortAlongGrid(Points& pts, SpatialGrid& grid, const ParallelLoops& par) {
  const std::size_t n = pts.source.size();
  const auto& order = grid.order();
  std::vector<float> pos(3 * n), nrm(3 * n);
  std::vector<std::uint32_t> source(n);
  par.forEach(static_cast<std::int64_t>(n), 8192, [&](std::int64_t i) {
    const std::uint32_t j = order[i];
    for (int k = 0; k < 3; ++k) {
      pos[3 * i + k] = pts.pos[3 * j + k];
      nrm[3 * i + k] = pts.nrm[3 * j + k];
    }
    source[i] = pts.source[j];
  });
  pts.pos.swap(pos);
  pts.nrm.swap(nrm);
  pts.source.swap(source);
  grid.setIdentityOrder();
}

// Slabs: whole grid columns along the major axis, n/8 points each (16k to 40k: enough slabs
// to balance two or more threads, few enough seams), but at least 8
// columns (16 radii) wide. Their number depends on the data only.
std::vector<std::uint32_t> slabStarts(const SpatialGrid& grid, std::size_t n) {
  std::vector<std::uint32_t> slab_start{0};
  const auto& cols = grid.columnStarts();
  const std::size_t target = std::min<std::size_t>(40000, std::max<std::size_t>(16000, n / 8));
  std::size_t width = 0;
  for (std::size_t c = 0; c + 1 < cols.size(); ++c) {
    ++width;
    if (cols[c + 1] - slab_start.back() >= target && width >= 8 && n - cols[c + 1] >= target / 2) {
      slab_start.push_back(cols[c + 1]);
      width = 0;
    }
  }
  slab_start.push_back(static_cast<std::uint32_t>(n));
  return slab_start;
}

// Every slab's front seeded and grown in parallel.
std::vector<Front> growSlabs(const Pass* pass, const std::vector<std::uint32_t>& slab_start, const ParallelLoops& par,
                             const std::function<void(double)>& slabs_done) {
  const std::size_t slabs = slab_start.size() - 1;
  std::vector<Front> fronts;
  fronts.reserve(slabs);
  for (std::size_t s = 0; s < slabs; ++s) {
    fronts.emplace_back(pass, slab_start[s], slab_start[s + 1]);
    // A surface mesh has about 2 triangles and 3 edges per vertex.
    const std::size_t pts_in_slab = slab_start[s + 1] - slab_start[s];
    fronts.back().edges.reserve(3 * pts_in_slab + pts_in_slab / 8 + 16);
    fronts.back().triangles.reserve(2 * pts_in_slab + pts_in_slab / 8 + 16);
  }
  std::atomic<std::size_t> done{0};
  par.forEach(static_cast<std::int64_t>(slabs), 1, [&](std::int64_t s) {
    fronts[s].seedAndGrow();
    if (slabs_done) slabs_done(static_cast<double>(++done) / static_cast<double>(slabs));
  });
  return fronts;
}

// Stitch: concatenate the slabs' edges and triangles (offsetting their ids) into one front
// over the whole cloud, and re-pivot the frozen edges.
void stitchSlabs(std::vector<Front>& fronts, const std::vector<std::uint32_t>& slab_start, std::vector<std::uint32_t>& vfirst,
                 std::vector<std::uint8_t>& tried, Front& global, const ParallelLoops& par) {
  const std::size_t slabs = fronts.size();
  std::vector<std::size_t> eoff(slabs + 1, 0), toff(slabs + 1, 0);
  for (std::size_t s = 0; s < slabs; ++s) {
    eoff[s + 1] = eoff[s] + fronts[s].edges.size();
    toff[s + 1] = toff[s] + fronts[s].triangles.size();
    global.seeds += fronts[s].seeds;
  }
  global.edges.resize(eoff[slabs]);
  global.triangles.resize(toff[slabs]);
  par.forEach(static_cast<std::int64_t>(slabs), 1, [&](std::int64_t s) {
    const auto off = static_cast<std::uint32_t>(eoff[s]);
    auto shift = [off](std::uint32_t e) { return e == kNone ? kNone : e + off; };
    Front& f = fronts[s];
    for (std::size_t i = 0; i < f.edges.size(); ++i) {
      Edge e = f.edges[i];
      e.next_a = shift(e.next_a);
      e.next_b = shift(e.next_b);
      global.edges[off + i] = e;
    }
    std::copy(f.triangles.begin(), f.triangles.end(), global.triangles.begin() + toff[s]);
    for (std::uint32_t v = slab_start[s]; v < slab_start[s + 1]; ++v) vfirst[v] = shift(vfirst[v]);
    f.edges = {};
    f.triangles = {};
  });
  fronts.clear();
  for (std::size_t e = 0; e < global.edges.size(); ++e)
    if (global.edges[e].state == kFrozen) {
      global.edges[e].state = kActive;
      global.push(static_cast<std::uint32_t>(e));
    }
  global.grow();
  // A seed that failed inside its slab fails again over the whole cloud unless it had to
  // leave out a neighbour of another slab (the orphans only get fewer).
  for (auto& t : tried) t = t == 2 ? 0 : t;
  global.seedAndGrow();
}

// Larger radii: every open edge pivots again, then unused points may seed. The triangles
// each radius added go to stats.
void pivotLargerRadii(const Points& pts, const std::vector<double>& radii, Pass& pass, std::vector<std::uint8_t>& tried,
                      Front& global, BallPivotingStats& stats, const ParallelLoops& par,
                      const std::function<void(double)>& radii_done) {
  for (std::size_t ri = 1; ri < radii.size(); ++ri) {
    if (radii_done) radii_done(static_cast<double>(ri - 1) / static_cast<double>(radii.size() - 1));
    const std::size_t before = global.triangles.size();
    SpatialGrid grid;
    grid.build(pts.pos, kCellPerRadius * radii[ri], pts.bounds.lo, pts.bounds.hi, par);
    pass.grid = &grid;
    pass.r = radii[ri];
    pass.r2 = radii[ri] * radii[ri];
    for (std::size_t e = 0; e < global.edges.size(); ++e)
      if (global.edges[e].state == kBoundary || global.edges[e].state == kFrozen) {
        global.edges[e].state = kActive;
        global.push(static_cast<std::uint32_t>(e));
      }
    global.grow();
    std::fill(tried.begin(), tried.end(), 0);
    global.seedAndGrow();
    pass.grid = nullptr;
    stats.triangles_per_radius.push_back(global.triangles.size() - before);
  }
}

}  // namespace

void BallPivoting::reconstruct(geometry::TriangleMesh& mesh) {
  if (!cloud_) throw InputError("ball pivoting", "no input cloud was set");
  for (double r : radii_)
    if (!(r > 0.0) || !std::isfinite(r)) throw InputError("ball pivoting", "radius " + std::to_string(r) + " mm is not positive");
  for (double f : factors_)
    if (!(f > 0.0) || !std::isfinite(f)) throw InputError("ball pivoting", "radius factor " + std::to_string(f) + " is not positive");
  if (radii_.empty() && factors_.empty()) throw InputError("ball pivoting", "neither radii nor radius factors were given");
  const ParallelLoops par(static_cast<int>(threads_));
  stats_ = BallPivotingStats{};
  const Cloud& cloud = *cloud_;
  using Clock = std::chrono::steady_clock;
  auto since = [](Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); };
  auto t_phase = Clock::now();

  Points pts = collectPoints(cloud, true);
  mesh = geometry::TriangleMesh{};
  mesh.vertices.reserve(cloud.size());
  mesh.vertex_normals.reserve(cloud.size());
  for (const auto& p : cloud) {
    mesh.vertices.emplace_back(p.x, p.y, p.z);
    mesh.vertex_normals.emplace_back(p.normal_x, p.normal_y, p.normal_z);
  }
  const std::size_t n = pts.source.size();
  stats_.skipped_points = cloud.size() - n;

  std::vector<double> radii = radii_;
  if (radii.empty()) {
    stats_.mean_spacing = mean_spacing_ > 0.0 ? mean_spacing_ : filters::meanPointSpacing(cloud, filters::kSurfaceSpacing);
    for (double f : factors_) radii.push_back(f * stats_.mean_spacing);
  }
  std::sort(radii.begin(), radii.end());
  radii.erase(std::unique(radii.begin(), radii.end()), radii.end());
  if (n < 3 || !(radii.front() > 0.0)) {
    stats_.radii = radii;
    stats_.unused_points = n;
    return;
  }
  stats_.radii = radii;

  std::vector<SpatialGrid> grids(1);
  grids[0].build(pts.pos, kCellPerRadius * radii[0], pts.bounds.lo, pts.bounds.hi, par);
  sortAlongGrid(pts, grids[0], par);

  std::vector<std::uint32_t> vfirst(n, kNone);
  std::vector<std::int32_t> vopen(n, 0);
  std::vector<std::uint8_t> tried(n, 0);
  Pass pass;
  pass.pos = pts.pos.data();
  pass.nrm = pts.nrm.data();
  pass.n = static_cast<std::uint32_t>(n);
  pass.cos_max = max_normal_angle_deg_ >= 90.0 ? 0.0 : std::cos(max_normal_angle_deg_ * 3.14159265358979323846 / 180.0);
  pass.vfirst = vfirst.data();
  pass.vopen = vopen.data();
  pass.tried = tried.data();
  pass.grid = &grids[0];
  pass.r = radii[0];
  pass.r2 = radii[0] * radii[0];

  const std::vector<std::uint32_t> slab_start = slabStarts(grids[0], n);
  const std::size_t slabs = slab_start.size() - 1;
  stats_.slabs = slabs;

  stats_.seconds_setup = since(t_phase);
  t_phase = Clock::now();
  // Progress by phase, weighted roughly as they take on a panel: setup 10 %, the slabs 50 %,
  // the stitch 10 %, the larger radii 30 %.
  auto report = [this](double from, double width) {
    return [this, from, width](double f) {
      if (progress_) progress_(from + width * f);
    };
  };
  report(0.0, 0.1)(1.0);
  std::vector<Front> fronts = growSlabs(&pass, slab_start, par, report(0.1, 0.5));

  // Stitch: concatenate the slabs' edges and triangles (offsetting their ids) into one front
  // over the whole cloud, and re-pivot the frozen edges.
  stats_.seconds_slabs = since(t_phase);
  t_phase = Clock::now();
  Front global(&pass, 0, static_cast<std::uint32_t>(n));
  global.setParallel(&par);
  stitchSlabs(fronts, slab_start, vfirst, tried, global, par);
  stats_.triangles_per_radius.push_back(global.triangles.size());
  stats_.seconds_stitch = since(t_phase);
  t_phase = Clock::now();

  report(0.6, 0.1)(1.0);
  pivotLargerRadii(pts, radii, pass, tried, global, stats_, par, report(0.7, 0.3));
  report(0.7, 0.3)(1.0);
  stats_.seconds_larger_radii = since(t_phase);
  stats_.seeds = global.seeds;
  std::size_t unused = 0;
  for (std::size_t v = 0; v < n; ++v) unused += vfirst[v] == kNone ? 1 : 0;
  stats_.unused_points = unused;

  mesh.triangles.resize(global.triangles.size());
  par.forEach(static_cast<std::int64_t>(global.triangles.size()), 16384, [&](std::int64_t t) {
    const auto& tri = global.triangles[t];
    mesh.triangles[t] = Eigen::Vector3i(static_cast<int>(pts.source[tri[0]]), static_cast<int>(pts.source[tri[1]]),
                                        static_cast<int>(pts.source[tri[2]]));
  });

  std::ostringstream msg;
  msg << "ball pivoting: " << n << " points, radii";
  for (double r : radii) msg << ' ' << r;
  msg << " mm, " << slabs << " slabs, " << mesh.triangles.size() << " triangles, " << unused << " points unused";
  log::detail(msg.str());
}

void BallPivoting::reconstruct(pcl::PolygonMesh& polygon_mesh) {
  geometry::TriangleMesh mesh;
  reconstruct(mesh);
  geometry::toPolygonMesh(mesh, polygon_mesh);
}

}  // namespace dingdent::surface
