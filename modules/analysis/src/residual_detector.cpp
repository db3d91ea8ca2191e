#include "dingdent/analysis/residual_detector.h"

#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <tuple>
#include <unordered_map>

#include "dingdent/analysis/robust_statistics.h"
#include "dingdent/common/error.h"
#include "dingdent/geometry/mesh_topology.h"

namespace dingdent::analysis {
namespace {

struct LocalQuadric {
  Eigen::Vector3d origin, e0, e1, n;
  Eigen::Matrix<double, 6, 1> q = Eigen::Matrix<double, 6, 1>::Zero();  // a u^2 + b uv + c v^2 + d u + e v + f
  // Robust sigma (1.4826 MAD) of the kept points about the final quadric: the noise of this
  // neighbourhood, the deformation and anything else beyond 2.5 sigmas left out.
  double sigma = 0.0;
  double kept_fraction = 1.0;  // of the disc's points, within 2.5 sigmas of the final quadric
  double residual(const Eigen::Vector3d& p) const {
    const Eigen::Vector3d d = p - origin;
    const double u = d.dot(e0), v = d.dot(e1), h = d.dot(n);
    return h - (q[0] * u * u + q[1] * u * v + q[2] * v * v + q[3] * u + q[4] * v + q[5]);
  }
};

// PCA frame of the points, normal turned to `outward`, then a least-squares quadric; the
// points beyond 2.5 robust sigmas are dropped and the quadric refitted (twice).
bool fitQuadric(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& outward, LocalQuadric& fit) {
  if (points.size() < 10) return false;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : points) cov += (p - mean) * (p - mean).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  fit.origin = mean;
  fit.n = eig.eigenvectors().col(0);
  if (fit.n.dot(outward) < 0) fit.n = -fit.n;
  fit.e0 = eig.eigenvectors().col(2);
  fit.e1 = fit.n.cross(fit.e0);
  std::vector<char> use(points.size(), 1);
  for (int pass = 0; pass < 3; ++pass) {
    Eigen::Matrix<double, 6, 6> A = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> b = Eigen::Matrix<double, 6, 1>::Zero();
    std::size_t used = 0;
    for (std::size_t i = 0; i < points.size(); ++i) {
      if (!use[i]) continue;
      const Eigen::Vector3d d = points[i] - fit.origin;
      const double u = d.dot(fit.e0), v = d.dot(fit.e1), h = d.dot(fit.n);
      Eigen::Matrix<double, 6, 1> row;
      row << u * u, u * v, v * v, u, v, 1.0;
      A += row * row.transpose();
      b += row * h;
      ++used;
    }
    if (used < 10) return pass > 0;
    fit.q = A.ldlt().solve(b);
    if (!fit.q.allFinite()) return false;
    std::vector<double> r(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) r[i] = fit.residual(points[i]);
    std::vector<double> kept;
    for (std::size_t i = 0; i < points.size(); ++i)
      if (use[i]) kept.push_back(r[i]);
    const RobustSpread s = robustSpread(kept);
    fit.sigma = s.sigma;
    fit.kept_fraction = static_cast<double>(kept.size()) / static_cast<double>(points.size());
    if (pass == 2) break;
    const double limit = 2.5 * std::max(s.sigma, 1e-9);
    for (std::size_t i = 0; i < points.size(); ++i) use[i] = std::abs(r[i] - s.median) <= limit;
  }
  return true;
}

// The fits search a subsample: one vertex per cube sized so that a fit disc holds about
// max_fit_points of them. Searching all vertices and thinning each answer cost a radius
// search of ~8 000 points per fit at 1 mm spacing (three quarters of the stage's time).
std::vector<std::uint32_t> fitSample(const geometry::TriangleMesh& mesh, double thin) {
  std::vector<std::uint32_t> sample;
  std::unordered_map<std::uint64_t, std::uint32_t> taken;
  taken.reserve(mesh.vertices.size() / 4 + 16);
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const auto& p = mesh.vertices[i];
    const auto q = [&](float x) { return static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(x / thin)) & 0x1fffff); };
    if (taken.emplace((q(p.x()) << 42) | (q(p.y()) << 21) | q(p.z()), static_cast<std::uint32_t>(i)).second)
      sample.push_back(static_cast<std::uint32_t>(i));
  }
  return sample;
}

// Cells of a quarter of the fit radius, each a list of its vertices, with its integer key.
struct FitCells {
  std::vector<std::tuple<long, long, long>> key;
  std::vector<std::vector<std::uint32_t>> members;
};

// Each cell's position in FitCells by its key: how a cell finds its neighbours.
std::map<std::tuple<long, long, long>, long> cellIndex(const FitCells& cells) {
  std::map<std::tuple<long, long, long>, long> index;
  for (std::size_t c = 0; c < cells.key.size(); ++c) index[cells.key[c]] = static_cast<long>(c);
  return index;
}

FitCells fitCells(const geometry::TriangleMesh& mesh, double cell) {
  std::map<std::tuple<long, long, long>, std::vector<std::uint32_t>> cells;
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const auto& p = mesh.vertices[i];
    cells[{static_cast<long>(std::floor(p.x() / cell)), static_cast<long>(std::floor(p.y() / cell)),
           static_cast<long>(std::floor(p.z() / cell))}]
        .push_back(static_cast<std::uint32_t>(i));
  }
  FitCells out;
  out.key.reserve(cells.size());
  out.members.reserve(cells.size());
  for (auto& [key, list] : cells) {
    out.key.push_back(key);
    out.members.push_back(std::move(list));
  }
  return out;
}

// How well a fit explains its disc: its robust scatter over the share of the disc it kept. A
// disc across a step or a crease keeps the larger side and leaves the other out; one beside it
// keeps nearly all its points at the same scatter.
double fitCost(const LocalQuadric& fit) { return fit.sigma / std::max(fit.kept_fraction, 1e-3); }
constexpr double kAdaptiveGain = 1.5;

// Per cell, the cell whose fit is its reference: its own, or with adaptive windows the best
// (fitCost) of the fits centred within a cell pitch of 2 (half the fit radius) of it, all of
// whose discs cover the cell. A vertex beside a design line is then measured against a disc on
// its own side of the line, not one the line runs through.
std::vector<long> referenceCells(const FitCells& cells, const std::vector<LocalQuadric>& fit, const std::vector<char>& ok,
                                 bool adaptive) {
  const long n = static_cast<long>(cells.key.size());
  std::vector<long> chosen(static_cast<std::size_t>(n), -1);
  for (long c = 0; c < n; ++c)
    if (ok[static_cast<std::size_t>(c)]) chosen[static_cast<std::size_t>(c)] = c;
  if (!adaptive) return chosen;
  const auto index = cellIndex(cells);
  for (long c = 0; c < n; ++c) {
    const auto [x, y, z] = cells.key[static_cast<std::size_t>(c)];
    // The own fit is left only for a clearly better one: the least of a dozen similar
    // scatters is lower by chance alone, and would lower the noise band everywhere.
    double best = ok[static_cast<std::size_t>(c)] ? fitCost(fit[static_cast<std::size_t>(c)]) / kAdaptiveGain : 1e300;
    for (long dx = -2; dx <= 2; ++dx)
      for (long dy = -2; dy <= 2; ++dy)
        for (long dz = -2; dz <= 2; ++dz) {
          if (dx * dx + dy * dy + dz * dz > 4) continue;
          const auto it = index.find({x + dx, y + dy, z + dz});
          if (it == index.end() || !ok[static_cast<std::size_t>(it->second)]) continue;
          const double cost = fitCost(fit[static_cast<std::size_t>(it->second)]);
          if (cost < best) {
            best = cost;
            chosen[static_cast<std::size_t>(c)] = it->second;
          }
        }
  }
  return chosen;
}

// Per cell, the robust scatter of the residuals of its vertices and its 26 neighbours' (a cube
// three cells wide, 0.75 fit radius: the scale of a deformation, not of the whole fit disc,
// which a design line or the car model's own curvature anywhere in it inflates). At most 200
// vertices a cell are read; NaN where fewer than 20 residuals are known.
std::vector<double> nearScatter(const FitCells& cells, const std::vector<double>& residual) {
  const long n = static_cast<long>(cells.key.size());
  const auto index = cellIndex(cells);
  std::vector<double> out(static_cast<std::size_t>(n), std::numeric_limits<double>::quiet_NaN());
#pragma omp parallel for schedule(dynamic)
  for (long c = 0; c < n; ++c) {
    const auto [x, y, z] = cells.key[static_cast<std::size_t>(c)];
    std::vector<double> values;
    for (long dx = -1; dx <= 1; ++dx)
      for (long dy = -1; dy <= 1; ++dy)
        for (long dz = -1; dz <= 1; ++dz) {
          const auto it = index.find({x + dx, y + dy, z + dz});
          if (it == index.end()) continue;
          const auto& members = cells.members[static_cast<std::size_t>(it->second)];
          const std::size_t stride = std::max<std::size_t>(1, members.size() / 200);
          for (std::size_t k = 0; k < members.size(); k += stride)
            if (std::isfinite(residual[members[k]])) values.push_back(residual[members[k]]);
        }
    if (values.size() >= 20) out[static_cast<std::size_t>(c)] = robustSpread(values).sigma;
  }
  return out;
}

}  // namespace

// Every vertex measured against the quadric of its cell (a quarter of the radius), fitted over
// the radius around the cell's centre.
ResidualDetector::ScaleFit ResidualDetector::fitAtRadius(const std::vector<Eigen::Vector3f>& normal, double radius) const {
  const geometry::TriangleMesh& mesh = *mesh_;
  const std::size_t nv = mesh.vertices.size();
  const double mean_edge = geometry::meanEdgeLength(mesh);
  const double thin = std::max(mean_edge, std::sqrt(M_PI * radius * radius / static_cast<double>(std::max<std::size_t>(1, max_fit_points_))));
  const std::vector<std::uint32_t> sample = fitSample(mesh, thin);
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  cloud->reserve(sample.size());
  for (std::uint32_t i : sample) cloud->push_back(pcl::PointXYZ(mesh.vertices[i].x(), mesh.vertices[i].y(), mesh.vertices[i].z()));
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  tree.setInputCloud(cloud);
  const FitCells cells = fitCells(mesh, radius / 4.0);
  const long n = static_cast<long>(cells.members.size());
  std::vector<LocalQuadric> fit(static_cast<std::size_t>(n));
  std::vector<char> ok(static_cast<std::size_t>(n), 0);
#pragma omp parallel for schedule(dynamic)
  for (long c = 0; c < n; ++c) {
    const std::vector<std::uint32_t>& in_cell = cells.members[static_cast<std::size_t>(c)];
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (std::uint32_t v : in_cell) centre += mesh.vertices[v].cast<double>();
    centre /= static_cast<double>(in_cell.size());
    std::vector<int> found;
    std::vector<float> d2;
    tree.radiusSearch(pcl::PointXYZ(static_cast<float>(centre.x()), static_cast<float>(centre.y()), static_cast<float>(centre.z())),
                      radius, found, d2);
    std::sort(found.begin(), found.end());
    const std::size_t stride = std::max<std::size_t>(1, (found.size() + max_fit_points_ - 1) / std::max<std::size_t>(1, max_fit_points_));
    std::vector<Eigen::Vector3d> points;
    Eigen::Vector3d outward = Eigen::Vector3d::Zero();
    for (std::size_t k = 0; k < found.size(); k += stride) {
      const std::size_t v = sample[static_cast<std::size_t>(found[k])];
      points.push_back(mesh.vertices[v].cast<double>());
      outward += normal[v].cast<double>();
    }
    ok[static_cast<std::size_t>(c)] = fitQuadric(points, outward, fit[static_cast<std::size_t>(c)]) ? 1 : 0;
  }

  ScaleFit out;
  out.residual.assign(nv, std::numeric_limits<double>::quiet_NaN());
  out.sigma.assign(nv, std::numeric_limits<double>::quiet_NaN());
  const std::vector<long> reference = referenceCells(cells, fit, ok, adaptive_windows_);
  std::size_t fits = 0;
  for (long c = 0; c < n; ++c) {
    fits += ok[static_cast<std::size_t>(c)] ? 1 : 0;
    const long r = reference[static_cast<std::size_t>(c)];
    if (r < 0) continue;
    out.cells_on_neighbour_disc += r != c ? 1 : 0;
    const LocalQuadric& q = fit[static_cast<std::size_t>(r)];
    for (std::uint32_t v : cells.members[static_cast<std::size_t>(c)]) {
      out.residual[v] = q.residual(mesh.vertices[v].cast<double>());
      out.sigma[v] = q.sigma;
    }
  }
  out.near_sigma.assign(nv, std::numeric_limits<double>::quiet_NaN());
  if (local_noise_ && near_noise_) {  // read only there (compute)
    const std::vector<double> near = nearScatter(cells, out.residual);
    for (long c = 0; c < n; ++c)
      for (std::uint32_t v : cells.members[static_cast<std::size_t>(c)]) out.near_sigma[v] = near[static_cast<std::size_t>(c)];
  }
  out.fits = fits;
  out.cells = static_cast<std::size_t>(n);
  return out;
}

void ResidualDetector::compute(std::vector<std::uint32_t>& above, std::vector<std::uint32_t>& below) {
  if (!mesh_ || mesh_->vertices.empty()) throw InputError("analysis.residual", "needs a non-empty mesh");
  if (!(fit_radius_mm_ > 0.0)) throw InputError("analysis.residual", "fit radius must be positive");
  // Outward from the winding: each vertex's sum of its triangles' unnormalised face normals.
  const std::vector<Eigen::Vector3f> normal = geometry::vertexNormalSums(*mesh_);
  ScaleFit coarse = fitAtRadius(normal, fit_radius_mm_);
  std::size_t fits = coarse.fits, fine_vertices = 0;
  if (fine_scale_ > 0.0 && fine_scale_ < 1.0) {
    const ScaleFit fine = fitAtRadius(normal, fine_scale_ * fit_radius_mm_);
    fits += fine.fits;
    fine_vertices = preferFineWhereCoarseMisfits(coarse, fine);
  }
  residuals_ = std::move(coarse.residual);
  local_sigma_ = std::move(coarse.sigma);
  if (near_noise_)
    for (std::size_t v = 0; v < local_sigma_.size(); ++v)
      if (std::isfinite(local_sigma_[v]) && coarse.near_sigma[v] < local_sigma_[v]) local_sigma_[v] = coarse.near_sigma[v];
  flagVertices(above, below);
  stats_.fit_radius_mm = fit_radius_mm_;
  stats_.fits = fits;
  stats_.fine_vertices = fine_vertices;
  stats_.cells = coarse.cells;  // its per-vertex vectors were moved out above, not these counts
  stats_.cells_on_neighbour_disc = coarse.cells_on_neighbour_disc;
  stats_.flagged = above.size() + below.size();
}

// Where the large reference scatters more than twice as much as the small one, it does not
// follow the panel (a design line, a handle's recess, a ripple crest inside its disc): there the
// small one is the reference. Elsewhere the large one stays, as a deformation up to --max-size
// wide is left out of its fit and pulls a small one towards itself.
std::size_t ResidualDetector::preferFineWhereCoarseMisfits(ScaleFit& coarse, const ScaleFit& fine) const {
  std::size_t taken = 0;
  for (std::size_t v = 0; v < coarse.residual.size(); ++v) {
    if (!std::isfinite(fine.sigma[v]) || !std::isfinite(fine.residual[v])) continue;
    if (std::isfinite(coarse.sigma[v]) && !(fine.sigma[v] * kFineMisfitRatio < coarse.sigma[v])) continue;
    coarse.residual[v] = fine.residual[v];
    coarse.sigma[v] = fine.sigma[v];
    coarse.near_sigma[v] = fine.near_sigma[v];
    ++taken;
  }
  return taken;
}

// A vertex is flagged when its residual exceeds k sigmas of the noise: its own neighbourhood's
// (local, the default: a quiet panel beside a rough background, or a fine part of a scan beside
// a coarse one, each judged by its own noise) or the whole mesh's. The local sigma is kept
// between a quarter of the whole mesh's (an exact, noiseless neighbourhood must not flag the
// chain's own resampling pattern) and the whole mesh's: a neighbourhood scattering more than
// the scan as a whole mostly holds what a quadric cannot follow (a design line, a recess; on
// the Ferrari panels the neighbourhoods' median sigma read 0.14 mm against 0.12 mm for the
// mesh), and judging it by that would hide the dents beside them.
void ResidualDetector::flagVertices(std::vector<std::uint32_t>& above, std::vector<std::uint32_t>& below) {
  const RobustSpread spread = robustSpread(residuals_);
  stats_ = {};
  stats_.noise_sigma_mm = spread.sigma;
  stats_.threshold_mm = std::max(k_ * spread.sigma, min_depth_mm_);
  stats_.local_sigma_median_mm = robustSpread(local_sigma_).median;
  above.clear();
  below.clear();
  for (std::size_t i = 0; i < residuals_.size(); ++i) {
    const double r = residuals_[i] - spread.median;
    if (!std::isfinite(r)) continue;
    const double sigma =
        local_noise_ && std::isfinite(local_sigma_[i]) ? std::clamp(local_sigma_[i], 0.25 * spread.sigma, spread.sigma) : spread.sigma;
    const double threshold = std::max(k_ * sigma, min_depth_mm_);
    if (r > threshold) above.push_back(static_cast<std::uint32_t>(i));
    if (r < -threshold) below.push_back(static_cast<std::uint32_t>(i));
  }
}

}  // namespace dingdent::analysis
