#include "dingdent/filters/panel_crown.h"

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "border_roll.h"
#include "sample_quantile.h"
#include "stride_sample.h"

namespace dingdent::filters {
namespace {

using Points = std::vector<Eigen::Vector3d>;

Points samplePoints(const Cloud& cloud, std::size_t max_points) {
  Points out;
  for (const Eigen::Vector3f& p : detail::strideSample(cloud, max_points)) out.push_back(p.cast<double>());
  return out;
}

// The panel's frame: origin at the centroid of the kept points, columns u, v, n (n the least
// principal axis).
struct Frame {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();
  Eigen::Vector3d local(const Eigen::Vector3d& p) const { return axes.transpose() * (p - origin); }
};

Frame principalFrame(const Points& pts, const std::vector<char>& kept) {
  Frame f;
  std::size_t n = 0;
  for (std::size_t i = 0; i < pts.size(); ++i)
    if (kept[i]) f.origin += pts[i], ++n;
  f.origin /= static_cast<double>(std::max<std::size_t>(n, 1));
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < pts.size(); ++i)
    if (kept[i]) cov += (pts[i] - f.origin) * (pts[i] - f.origin).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(cov);
  // Eigen sorts the eigenvalues increasingly: largest first in u, the smallest is n.
  f.axes.col(0) = solver.eigenvectors().col(2);
  f.axes.col(1) = solver.eigenvectors().col(1);
  f.axes.col(2) = f.axes.col(0).cross(f.axes.col(1)).normalized();
  return f;
}

// h = a x^2 + b xy + c y^2 + d x + e y + f in coordinates scaled by 1/scale (conditioning).
struct Quadric {
  Eigen::Matrix<double, 6, 1> k = Eigen::Matrix<double, 6, 1>::Zero();
  double scale = 1.0;
  static Eigen::Matrix<double, 6, 1> terms(double x, double y) {
    Eigen::Matrix<double, 6, 1> t;
    t << x * x, x * y, y * y, x, y, 1.0;
    return t;
  }
  double curvedPart(const Eigen::Vector3d& l) const {
    const double x = l.x() / scale, y = l.y() / scale;
    return k[0] * x * x + k[1] * x * y + k[2] * y * y;
  }
  double residual(const Eigen::Vector3d& l) const { return l.z() - terms(l.x() / scale, l.y() / scale).dot(k); }
};

Quadric fitQuadric(const Points& pts, const std::vector<char>& kept, const Frame& frame, double scale) {
  Eigen::Matrix<double, 6, 6> ata = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 1> atb = Eigen::Matrix<double, 6, 1>::Zero();
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (!kept[i]) continue;
    const Eigen::Vector3d l = frame.local(pts[i]);
    const auto t = Quadric::terms(l.x() / scale, l.y() / scale);
    ata += t * t.transpose();
    atb += t * l.z();
  }
  Quadric q;
  q.scale = scale;
  q.k = ata.ldlt().solve(atb);
  if (!q.k.allFinite()) q.k.setZero();
  return q;
}

std::vector<double> absResiduals(const Points& pts, const Frame& frame, const Quadric& q) {
  std::vector<double> r(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) r[i] = std::abs(q.residual(frame.local(pts[i])));
  return r;
}

double extentOf(const Points& pts) {
  Eigen::Vector3d lo = pts.front(), hi = pts.front();
  for (const auto& p : pts) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  return (hi - lo).norm();
}

// The border's roll (border_roll.h) over the same fit: its side is the inside.
void readRoll(const Points& pts, const Frame& frame, const Quadric& quadric, PanelCrown& crown) {
  std::vector<Eigen::Vector2d> xy(pts.size());
  std::vector<double> residual(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Eigen::Vector3d l = frame.local(pts[i]);
    xy[i] = l.head<2>();
    residual[i] = quadric.residual(l);
  }
  const detail::BorderRollReading roll = detail::readBorderRoll(xy, residual, crown.noise_mm);
  crown.roll_decided = roll.decided;
  crown.roll_drop_mm = roll.drop_mm;
  crown.roll_sectors = roll.sectors;
  crown.roll_sectors_agreeing = roll.sectors_agreeing;
  crown.roll_outside = roll.drop_mm <= 0.0 ? crown.axis : Eigen::Vector3f(-crown.axis);
}

}  // namespace

PanelCrown estimatePanelCrown(const Cloud& cloud, const PanelCrownSettings& settings) {
  PanelCrown crown;
  const Points pts = samplePoints(cloud, settings.max_points);
  crown.points = pts.size();
  if (pts.size() < 10) return crown;
  crown.extent_mm = extentOf(pts);
  const double scale = std::max(1e-6, 0.5 * crown.extent_mm);
  std::vector<char> kept(pts.size(), 1);
  Frame frame;
  Quadric quadric;
  for (int round = 0;; ++round) {
    frame = principalFrame(pts, kept);
    quadric = fitQuadric(pts, kept, frame, scale);
    if (round == settings.rounds) break;
    const std::vector<double> r = absResiduals(pts, frame, quadric);
    const double bound = detail::quantile(r, settings.keep_fraction);
    for (std::size_t i = 0; i < pts.size(); ++i) kept[i] = r[i] <= bound;
  }
  double curved = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < pts.size(); ++i)
    if (kept[i]) curved += quadric.curvedPart(frame.local(pts[i])), ++n;
  crown.sagitta_mm = -curved / static_cast<double>(std::max<std::size_t>(n, 1));
  crown.noise_mm = 1.4826 * detail::quantile(absResiduals(pts, frame, quadric), 0.5);
  crown.centroid = frame.origin.cast<float>();
  crown.axis = frame.axes.col(2).cast<float>();
  crown.outside = crown.sagitta_mm >= 0.0 ? crown.axis : Eigen::Vector3f(-crown.axis);
  const double s = std::abs(crown.sagitta_mm);
  crown.decided = s >= settings.min_sagitta_mm && s >= settings.min_sagitta_to_noise * crown.noise_mm;
  readRoll(pts, frame, quadric, crown);
  return crown;
}

Eigen::Vector3f PanelCrown::viewpointOn(const Eigen::Vector3f& side) const {
  return centroid + side * static_cast<float>(2.0 * std::max(extent_mm, 1.0));
}

std::string PanelCrown::describeRoll() const {
  char buffer[160];
  std::snprintf(buffer, sizeof buffer, "its border drops %.3f mm to one side in %d of %d sectors", std::abs(roll_drop_mm),
                roll_sectors_agreeing, roll_sectors);
  return buffer;
}

std::string PanelCrown::describe() const {
  char buffer[256];
  const double ratio = noise_mm > 0.0 ? std::abs(sagitta_mm) / noise_mm : 0.0;
  std::snprintf(buffer, sizeof buffer, "crown sagitta %.3f mm over %.3f mm residual noise (%.1fx) across %.0f mm",
                std::abs(sagitta_mm), noise_mm, ratio, extent_mm);
  return buffer;
}

}  // namespace dingdent::filters
