// injectIntoRealScan / writeInjectedScan: see real_scan_injection.h for the method.
#include "dingdent/synth/real_scan_injection.h"

#include <pcl/io/pcd_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/ransac.h>
#include <pcl/sample_consensus/sac_model_plane.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <array>
#include <cmath>
#include <exception>
#include <filesystem>
#include <limits>
#include <sstream>

#include "dingdent/common/error.h"
#include "dingdent/io/quiet_libraries.h"
#include "dingdent/synth/npz_model.h"
#include "dingdent/synth/random.h"

namespace dingdent::synth {
namespace {

using XyzCloud = pcl::PointCloud<pcl::PointXYZ>;

bool isFinite(const Eigen::Vector3f& p) { return std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.z()); }

struct Plane {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double distance(const Eigen::Vector3f& p) const { return (p.cast<double>() - point).dot(normal); }
};

// Least squares: the centroid and the covariance's smallest principal axis.
Plane fitPlane(const std::vector<Eigen::Vector3f>& points, const std::vector<std::uint32_t>& indices) {
  Plane plane;
  for (std::uint32_t i : indices) plane.point += points[i].cast<double>();
  plane.point /= static_cast<double>(indices.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (std::uint32_t i : indices) {
    const Eigen::Vector3d d = points[i].cast<double>() - plane.point;
    cov += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  plane.normal = eig.eigenvectors().col(0).normalized();
  return plane;
}

std::vector<std::uint32_t> planeInliers(const std::vector<Eigen::Vector3f>& points, const std::vector<std::uint32_t>& finite,
                                        const Plane& plane, double threshold) {
  std::vector<std::uint32_t> inliers;
  for (std::uint32_t i : finite)
    if (std::abs(plane.distance(points[i])) <= threshold) inliers.push_back(i);
  return inliers;
}

// The dominant plane: PCL's RANSAC (its fixed seed), then two least-squares refits.
Plane dominantPlane(const std::vector<Eigen::Vector3f>& points, const std::vector<std::uint32_t>& finite, double threshold,
                    const std::string& path) {
  XyzCloud::Ptr cloud(new XyzCloud);
  cloud->reserve(finite.size());
  for (std::uint32_t i : finite) cloud->push_back(pcl::PointXYZ(points[i].x(), points[i].y(), points[i].z()));
  // RANSAC as pcl::SACSegmentation runs it (SACMODEL_PLANE, SAC_RANSAC), called directly: the
  // model's sampler has PCL's fixed seed (random = false), so the plane is deterministic.
  pcl::SampleConsensusModelPlane<pcl::PointXYZ>::Ptr model(new pcl::SampleConsensusModelPlane<pcl::PointXYZ>(cloud, false));
  pcl::RandomSampleConsensus<pcl::PointXYZ> ransac_plane(model, threshold);
  ransac_plane.setMaxIterations(500);
  pcl::Indices ransac;
  {
    io::QuietLibraries quiet;
    if (ransac_plane.computeModel()) ransac_plane.getInliers(ransac);
  }
  if (ransac.size() < 3) throw InputError(path, "no plane found in the scan (RANSAC found no inliers)");
  std::vector<std::uint32_t> inliers;
  for (auto k : ransac) inliers.push_back(finite[static_cast<std::size_t>(k)]);
  Plane plane;
  for (int pass = 0; pass < 2; ++pass) {
    plane = fitPlane(points, inliers);
    inliers = planeInliers(points, finite, plane, threshold);
    if (inliers.size() < 3) throw InputError(path, "no plane found in the scan (the refit lost its inliers)");
  }
  return plane;
}

// Inliers' in-plane coordinates binned into square cells, for "any inlier within r of (s, t)".
class PlaneGrid {
public:
  PlaneGrid(const std::vector<Eigen::Vector2d>& st, double cell) : st_(st), cell_(cell) {
    lo_ = hi_ = st.front();
    for (const auto& q : st) lo_ = lo_.cwiseMin(q), hi_ = hi_.cwiseMax(q);
    nx_ = static_cast<int>((hi_.x() - lo_.x()) / cell_) + 1;
    ny_ = static_cast<int>((hi_.y() - lo_.y()) / cell_) + 1;
    start_.assign(static_cast<std::size_t>(nx_) * ny_ + 1, 0);
    for (const auto& q : st) ++start_[cellOf(q) + 1];
    for (std::size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
    std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
    order_.resize(st.size());
    for (std::uint32_t k = 0; k < st.size(); ++k) order_[fill[cellOf(st[k])]++] = k;
  }
  const Eigen::Vector2d& lo() const { return lo_; }
  const Eigen::Vector2d& hi() const { return hi_; }

  // Calls f(k) for every inlier k (index into st) within r of q.
  template <typename F>
  void forEachNear(const Eigen::Vector2d& q, double r, F&& f) const {
    const int x0 = std::max(0, static_cast<int>(std::floor((q.x() - r - lo_.x()) / cell_)));
    const int x1 = std::min(nx_ - 1, static_cast<int>(std::floor((q.x() + r - lo_.x()) / cell_)));
    const int y0 = std::max(0, static_cast<int>(std::floor((q.y() - r - lo_.y()) / cell_)));
    const int y1 = std::min(ny_ - 1, static_cast<int>(std::floor((q.y() + r - lo_.y()) / cell_)));
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const std::size_t c = static_cast<std::size_t>(y) * nx_ + x;
        for (std::uint32_t j = start_[c]; j < start_[c + 1]; ++j)
          if ((st_[order_[j]] - q).squaredNorm() <= r * r) f(order_[j]);
      }
  }
  bool anyNear(const Eigen::Vector2d& q, double r) const {
    bool found = false;
    forEachNear(q, r, [&](std::uint32_t) { found = true; });
    return found;
  }

private:
  std::size_t cellOf(const Eigen::Vector2d& q) const {
    const int x = std::min(nx_ - 1, static_cast<int>((q.x() - lo_.x()) / cell_));
    const int y = std::min(ny_ - 1, static_cast<int>((q.y() - lo_.y()) / cell_));
    return static_cast<std::size_t>(y) * nx_ + x;
  }
  const std::vector<Eigen::Vector2d>& st_;
  double cell_;
  Eigen::Vector2d lo_, hi_;
  int nx_ = 0, ny_ = 0;
  std::vector<std::uint32_t> start_, order_;
};

// Probe points on a raster over the inliers' in-plane box: covered or not.
struct ProbeRaster {
  Eigen::Vector2d lo;
  double step = 2.0;
  int nx = 0, ny = 0;
  std::vector<std::uint8_t> covered;

  ProbeRaster(const PlaneGrid& grid, double step_mm, double reach) : lo(grid.lo()), step(step_mm) {
    nx = static_cast<int>((grid.hi().x() - lo.x()) / step) + 1;
    ny = static_cast<int>((grid.hi().y() - lo.y()) / step) + 1;
    covered.resize(static_cast<std::size_t>(nx) * ny);
    for (int y = 0; y < ny; ++y)
      for (int x = 0; x < nx; ++x)
        covered[static_cast<std::size_t>(y) * nx + x] = grid.anyNear(lo + step * Eigen::Vector2d(x, y), reach);
  }

  // The footprint (radius) plus margin well covered, and every sector of the margin ring.
  bool wellCovered(const Eigen::Vector2d& c, double radius, double margin, double min_coverage) const {
    const double outer = radius + margin;
    std::size_t total = 0, hit = 0;
    std::array<std::size_t, 8> ring_total{}, ring_hit{};
    const int x0 = static_cast<int>(std::floor((c.x() - outer - lo.x()) / step));
    const int x1 = static_cast<int>(std::ceil((c.x() + outer - lo.x()) / step));
    const int y0 = static_cast<int>(std::floor((c.y() - outer - lo.y()) / step));
    const int y1 = static_cast<int>(std::ceil((c.y() + outer - lo.y()) / step));
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const Eigen::Vector2d d = lo + step * Eigen::Vector2d(x, y) - c;
        const double rho = d.norm();
        if (rho > outer) continue;
        const bool in = x >= 0 && y >= 0 && x < nx && y < ny && covered[static_cast<std::size_t>(y) * nx + x];
        ++total;
        hit += in;
        if (rho > radius) {
          const int sector = static_cast<int>(std::floor((std::atan2(d.y(), d.x()) + M_PI) / (M_PI / 4))) & 7;
          ++ring_total[sector];
          ring_hit[sector] += in;
        }
      }
    if (total == 0 || static_cast<double>(hit) < min_coverage * static_cast<double>(total)) return false;
    for (int s = 0; s < 8; ++s)
      if (ring_total[s] == 0 || 2 * ring_hit[s] < ring_total[s]) return false;
    return true;
  }
};

// RMS residual to a plane fitted per group (groups of fewer than 16 inliers skipped), with
// the fit's three degrees of freedom taken off.
double blockNoise(const std::vector<Eigen::Vector3f>& points, const std::vector<std::vector<std::uint32_t>>& groups) {
  double sum = 0.0, dof = 0.0;
  for (const auto& g : groups) {
    if (g.size() < 16) continue;
    const Plane p = fitPlane(points, g);
    for (std::uint32_t i : g) sum += p.distance(points[i]) * p.distance(points[i]);
    dof += static_cast<double>(g.size()) - 3.0;
  }
  return dof > 0.0 ? std::sqrt(sum / dof) : 0.0;
}

void checkOptions(const RealScanInjection& o, const std::string& path) {
  std::ostringstream why;
  if (!(o.unit_scale > 0.0)) why << "unit_scale must be positive";
  else if (o.count < 1) why << "count must be at least 1";
  else if (!(o.diameter_min_mm > 0.0 && o.diameter_min_mm <= o.diameter_max_mm))
    why << "need 0 < diameter_min_mm <= diameter_max_mm";
  else if (!(o.depth_min_mm > 0.0 && o.depth_min_mm <= o.depth_max_mm)) why << "need 0 < depth_min_mm <= depth_max_mm";
  else if (!(o.ding_share >= 0.0 && o.ding_share <= 1.0)) why << "ding_share must lie in [0, 1]";
  else if (o.profiles.empty()) why << "no deformation profiles to draw from";
  else if (!(o.min_gap_mm >= 0.0 && o.margin_mm >= 0.0)) why << "min_gap_mm and margin_mm must not be negative";
  else if (!(o.plane_threshold_mm > 0.0 && o.probe_step_mm > 0.0 && o.probe_reach_mm > 0.0))
    why << "plane_threshold_mm, probe_step_mm and probe_reach_mm must be positive";
  else if (!(o.min_coverage > 0.0 && o.min_coverage <= 1.0) || o.max_attempts < 1)
    why << "need 0 < min_coverage <= 1 and max_attempts >= 1";
  if (!why.str().empty()) throw InputError(path, "cannot inject defects: " + why.str());
}

// The PCD as PCL reads it (its complaints kept quiet: the caller gets InputErrors).
XyzCloud readPcd(const std::string& path) {
  XyzCloud file;
  int status = -1;
  try {
    io::QuietLibraries quiet;
    status = pcl::io::loadPCDFile(path, file);
  } catch (const std::exception& e) {
    throw InputError(path, std::string("cannot read the PCD: ") + e.what());
  }
  if (status < 0) throw InputError(path, "cannot read the PCD (PCL's reader failed with code " + std::to_string(status) + ")");
  return file;
}

// The file's points in mm (every one, organised as in the file), and the indices of the
// finite ones.
std::vector<Eigen::Vector3f> pointsInMm(const XyzCloud& file, double unit_scale, std::vector<std::uint32_t>& finite) {
  std::vector<Eigen::Vector3f> mm(file.size());
  for (std::size_t i = 0; i < file.size(); ++i) {
    const pcl::PointXYZ& p = file[i];
    mm[i] = Eigen::Vector3f(static_cast<float>(static_cast<double>(p.x) * unit_scale),
                            static_cast<float>(static_cast<double>(p.y) * unit_scale),
                            static_cast<float>(static_cast<double>(p.z) * unit_scale));
    if (isFinite(mm[i])) finite.push_back(static_cast<std::uint32_t>(i));
  }
  return mm;
}

// The dominant plane with its normal toward the sensor, an in-plane frame (u, v), and its
// inliers in that frame: in-plane coordinates st and heights off the plane (the residual).
struct PlaneFrame {
  Plane plane;
  std::vector<std::uint32_t> inliers;
  Eigen::Vector3d u, v;
  std::vector<Eigen::Vector2d> st;
  std::vector<double> residual;
};

PlaneFrame planeFrame(const std::vector<Eigen::Vector3f>& mm, const std::vector<std::uint32_t>& finite,
                      const RealScanInjection& o, const std::string& path, InjectedScan& out) {
  PlaneFrame f;
  f.plane = dominantPlane(mm, finite, o.plane_threshold_mm, path);
  if (f.plane.normal.dot(out.viewpoint - f.plane.point) < 0.0) f.plane.normal = -f.plane.normal;
  f.inliers = planeInliers(mm, finite, f.plane, o.plane_threshold_mm);
  const Eigen::Vector3d& n = f.plane.normal;
  Eigen::Index axis = 0;
  n.cwiseAbs().minCoeff(&axis);
  f.u = (Eigen::Vector3d::Unit(axis) - n * n[axis]).normalized();
  f.v = n.cross(f.u);
  f.st.resize(f.inliers.size());
  f.residual.resize(f.inliers.size());
  double ripple = 0.0;
  for (std::size_t k = 0; k < f.inliers.size(); ++k) {
    const Eigen::Vector3d d = mm[f.inliers[k]].cast<double>() - f.plane.point;
    f.st[k] = Eigen::Vector2d(d.dot(f.u), d.dot(f.v));
    f.residual[k] = d.dot(n);
    ripple += f.residual[k] * f.residual[k];
  }
  out.plane_normal = n;
  out.plane_point = f.plane.point;
  out.plane_inliers = f.inliers.size();
  out.ripple_rms_mm = std::sqrt(ripple / static_cast<double>(f.inliers.size()));
  return f;
}

// Noise: of 8 x 8 pixel blocks of an organised file, else of 8 x 8 mm in-plane cells.
double pixelNoise(const XyzCloud& file, const std::vector<Eigen::Vector3f>& mm, const PlaneFrame& f,
                  const PlaneGrid& cells) {
  const bool organised_file = file.height > 1;
  const std::uint32_t w = file.width;
  const int bx = organised_file ? static_cast<int>((w + 7) / 8) : static_cast<int>((cells.hi().x() - cells.lo().x()) / 8.0) + 1;
  const int by = organised_file ? static_cast<int>((file.height + 7) / 8) : static_cast<int>((cells.hi().y() - cells.lo().y()) / 8.0) + 1;
  std::vector<std::vector<std::uint32_t>> groups(static_cast<std::size_t>(bx) * by);
  for (std::size_t k = 0; k < f.inliers.size(); ++k) {
    const int x = organised_file ? static_cast<int>(f.inliers[k] % w / 8) : static_cast<int>((f.st[k].x() - cells.lo().x()) / 8.0);
    const int y = organised_file ? static_cast<int>(f.inliers[k] / w / 8) : static_cast<int>((f.st[k].y() - cells.lo().y()) / 8.0);
    groups[static_cast<std::size_t>(std::min(y, by - 1)) * bx + std::min(x, bx - 1)].push_back(f.inliers[k]);
  }
  return blockNoise(mm, groups);
}

// Placement: o.count defects of random size, depth, type and profile, each at a random place
// on the plane's well-covered data, apart from the others. Throws when one finds no place.
std::vector<Deformation> placeDefects(const RealScanInjection& o, const PlaneGrid& grid, Random& rng,
                                      const std::string& path) {
  const ProbeRaster probes(grid, o.probe_step_mm, o.probe_reach_mm);
  std::vector<Deformation> placed_defects;
  for (int k = 0; k < o.count; ++k) {
    Deformation d;
    d.diameter_mm = rng.uniform(o.diameter_min_mm, o.diameter_max_mm);
    d.depth_mm = rng.uniform(o.depth_min_mm, o.depth_max_mm);
    d.type = rng.chance(o.ding_share) ? DeformationType::Ding : DeformationType::Dent;
    d.profile = o.profiles[rng.index(o.profiles.size())];
    bool placed = false;
    for (int attempt = 0; attempt < o.max_attempts && !placed; ++attempt) {
      const Eigen::Vector2d c(rng.uniform(grid.lo().x(), grid.hi().x()), rng.uniform(grid.lo().y(), grid.hi().y()));
      bool apart = true;
      for (const Deformation& e : placed_defects)
        apart = apart && (c - e.position).norm() >= d.majorRadius() + e.majorRadius() + o.min_gap_mm;
      if (!apart || !grid.anyNear(c, 1.0) || !probes.wellCovered(c, d.majorRadius(), o.margin_mm, o.min_coverage)) continue;
      d.position = c;
      placed = true;
    }
    if (!placed) {
      std::ostringstream why;
      why << "cannot place " << o.count << " defects on the plane's well-covered data: defect " << k + 1 << " ("
          << d.diameter_mm << " mm) found no place in " << o.max_attempts << " draws after " << k
          << " fitted (min_gap_mm " << o.min_gap_mm << ", margin_mm " << o.margin_mm << ")";
      throw InputError(path, why.str());
    }
    placed_defects.push_back(d);
  }
  return placed_defects;
}

// Displacement of the plane's inliers inside the footprints, along the plane's normal.
// Returns which points moved (indexed like mm).
std::vector<std::uint8_t> displaceInliers(const PlaneFrame& f, const std::vector<Deformation>& deformations,
                                          std::vector<Eigen::Vector3f>& mm) {
  std::vector<std::uint8_t> displaced(mm.size(), 0);
  for (std::size_t k = 0; k < f.inliers.size(); ++k)
    for (const Deformation& d : deformations) {
      const Eigen::Vector2d off = f.st[k] - d.position;
      if (off.norm() >= d.majorRadius()) continue;
      const Eigen::Vector3f p = mm[f.inliers[k]];
      mm[f.inliers[k]] = (p.cast<double>() + f.plane.normal * d.displacement(off)).cast<float>();
      displaced[f.inliers[k]] = 1;
    }
  return displaced;
}

// Truth, in mm: each defect's centre on the scanned surface (the plane lifted by the mean
// residual within 1.5 mm of it, plus the defect's own displacement there).
void writeTruth(const RealScanInjection& o, const PlaneFrame& f, const PlaneGrid& grid, InjectedScan& out) {
  const Eigen::Vector3d& n = f.plane.normal;
  out.truth.min_size_mm = 0.8 * o.diameter_min_mm;
  out.truth.max_size_mm = 1.2 * o.diameter_max_mm;
  out.truth.viewpoint = out.viewpoint;
  out.truth.noise_sigma_mm = out.pixel_noise_mm;
  for (const Deformation& d : out.deformations) {
    double lift = 0.0;
    int near = 0;
    grid.forEachNear(d.position, 1.5, [&](std::uint32_t k) { lift += f.residual[k], ++near; });
    evaluation::TruthDeformation t;
    t.type = deformationTypeName(d.type);
    t.center = f.plane.point + f.u * d.position.x() + f.v * d.position.y() +
               n * (lift / std::max(near, 1) + d.displacement(Eigen::Vector2d::Zero()));
    t.radius_mm = d.majorRadius();
    t.depth_mm = d.depth_mm;
    t.profile = deformationProfileName(d.profile);
    t.minor_radius_mm = d.minorRadius();
    t.orientation_deg = d.orientation_deg;
    t.normal = n;
    out.truth.deformations.push_back(t);
  }
}

// Output points: every one, organised as in the file, or only the finite ones.
void outputPoints(const RealScanInjection& o, const XyzCloud& file, const std::vector<std::uint32_t>& finite,
                  std::vector<Eigen::Vector3f> mm, std::vector<std::uint8_t> displaced, InjectedScan& out) {
  if (o.organised) {
    out.points = std::move(mm);
    out.displaced = std::move(displaced);
    out.source_index.resize(out.points.size());
    for (std::size_t i = 0; i < out.points.size(); ++i) out.source_index[i] = static_cast<std::uint32_t>(i);
    out.width = file.width;
    out.height = file.height;
  } else {
    for (std::uint32_t i : finite) {
      out.points.push_back(mm[i]);
      out.displaced.push_back(displaced[i]);
      out.source_index.push_back(i);
    }
    out.width = static_cast<std::uint32_t>(out.points.size());
    out.height = 1;
  }
}

}  // namespace

InjectedScan injectIntoRealScan(const RealScanInjection& o, std::uint64_t seed) {
  const std::string path = resolveDataFile(o.file).string();
  checkOptions(o, path);
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path, "scan file does not exist");
  const XyzCloud file = readPcd(path);

  InjectedScan out;
  out.source = path;
  out.viewpoint = file.sensor_origin_.head<3>().cast<double>() * o.unit_scale;
  std::vector<std::uint32_t> finite;
  std::vector<Eigen::Vector3f> mm = pointsInMm(file, o.unit_scale, finite);
  if (finite.size() < 3) throw InputError(path, "the scan has fewer than 3 finite points");

  const PlaneFrame frame = planeFrame(mm, finite, o, path, out);
  const PlaneGrid grid(frame.st, o.probe_reach_mm);
  out.pixel_noise_mm = pixelNoise(file, mm, frame, grid);
  Random rng(seed);
  out.deformations = placeDefects(o, grid, rng, path);
  std::vector<std::uint8_t> displaced = displaceInliers(frame, out.deformations, mm);
  writeTruth(o, frame, grid, out);
  outputPoints(o, file, finite, std::move(mm), std::move(displaced), out);
  return out;
}

void writeInjectedScan(const InjectedScan& scan, const std::string& path, bool metres) {
  const double f = metres ? 1e-3 : 1.0;
  XyzCloud cloud;
  cloud.reserve(scan.points.size());
  bool dense = true;
  for (const Eigen::Vector3f& p : scan.points) {
    dense = dense && isFinite(p);
    cloud.push_back(pcl::PointXYZ(static_cast<float>(p.x() * f), static_cast<float>(p.y() * f), static_cast<float>(p.z() * f)));
  }
  cloud.width = scan.width;
  cloud.height = scan.height;
  cloud.is_dense = dense;
  cloud.sensor_origin_ = Eigen::Vector4f(static_cast<float>(scan.viewpoint.x() * f), static_cast<float>(scan.viewpoint.y() * f),
                                         static_cast<float>(scan.viewpoint.z() * f), 0.0f);
  cloud.sensor_orientation_ = Eigen::Quaternionf::Identity();
  if (cloud.empty() || static_cast<std::size_t>(cloud.width) * cloud.height != cloud.size())
    throw InputError(path, "cannot write the injected scan: no points, or width x height does not match them");
  int status = -1;
  try {
    io::QuietLibraries quiet;
    status = pcl::io::savePCDFileBinaryCompressed(path, cloud);
  } catch (const std::exception& e) {
    throw InputError(path, std::string("cannot write the PCD: ") + e.what());
  }
  if (status < 0) throw InputError(path, "cannot write the PCD (PCL's writer failed with code " + std::to_string(status) + ")");
}

}  // namespace dingdent::synth
