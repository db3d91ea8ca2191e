#include "dingdent/classification/reference_surface.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace dingdent::classification {
namespace {
Eigen::Matrix<double, 6, 1> monomials(double x, double y) {
  Eigen::Matrix<double, 6, 1> m;
  m << 1.0, x, y, x * x, x * y, y * y;
  return m;
}
}  // namespace

double ReferenceSurface::height(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d d = p - plane.point;
  const double z = d.dot(plane.normal);
  if (kind == ReferenceKind::Plane) return z;
  return z - quadric.dot(monomials(d.dot(u), d.dot(w)));
}

ReferenceSurface fitReferenceSurface(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& outside,
                                     ReferenceKind kind) {
  ReferenceSurface s;
  s.plane = fitPlane(points);
  if (!s.plane.valid) return s;
  if (s.plane.normal.dot(outside) < 0.0) s.plane.normal = -s.plane.normal;
  s.u = s.plane.normal.unitOrthogonal();
  s.w = s.plane.normal.cross(s.u);
  s.robust_sigma = s.plane.robust_sigma;
  if (kind != ReferenceKind::Quadric || points.size() < 12) return s;

  // Least squares in scaled coordinates (so the normal equations stay well conditioned
  // whatever the units), solved by a rank-revealing QR.
  double scale = 0.0;
  for (const auto& p : points) scale = std::max(scale, (p - s.plane.point).norm());
  if (!(scale > 0.0)) return s;
  Eigen::MatrixXd a(points.size(), 6);
  Eigen::VectorXd b(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d d = (points[i] - s.plane.point) / scale;
    a.row(static_cast<Eigen::Index>(i)) = monomials(d.dot(s.u), d.dot(s.w)).transpose();
    b[static_cast<Eigen::Index>(i)] = d.dot(s.plane.normal);
  }
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(a);
  qr.setThreshold(1e-6);
  if (qr.rank() < 6) return s;  // points on a line or bunched: the plane it is
  const Eigen::VectorXd c = qr.solve(b);
  // Back to mm: z = scale * q(x / scale, y / scale).
  s.quadric << c[0] * scale, c[1], c[2], c[3] / scale, c[4] / scale, c[5] / scale;
  s.kind = ReferenceKind::Quadric;
  std::vector<double> dist(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) dist[i] = std::abs(s.height(points[i]));
  auto mid = dist.begin() + static_cast<long>(dist.size() / 2);
  std::nth_element(dist.begin(), mid, dist.end());
  s.robust_sigma = 1.4826 * *mid;
  return s;
}

ReferenceSurface fitReferenceSurfaceTrimmed(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& outside,
                                            ReferenceKind kind, double trim_sigmas, int rounds) {
  ReferenceSurface s = fitReferenceSurface(points, outside, kind);
  std::vector<Eigen::Vector3d> kept;
  std::vector<double> r(points.size()), spread(points.size());
  for (int round = 0; round < rounds && s.plane.valid; ++round) {
    // Distances from the residuals' median: a feature in the ring tilts the first fit, so its
    // points are not the only ones far from it. The first rounds keep the closest three
    // quarters (trimmed least squares: converges to the undamaged majority); the last keeps
    // every point within trim_sigmas robust sigmas of the now clean fit.
    for (std::size_t i = 0; i < points.size(); ++i) r[i] = s.height(points[i]);
    spread = r;
    auto mid = spread.begin() + static_cast<long>(spread.size() / 2);
    std::nth_element(spread.begin(), mid, spread.end());
    const double median = *mid;
    for (std::size_t i = 0; i < points.size(); ++i) spread[i] = std::abs(r[i] - median);
    double limit;
    if (round + 1 < rounds) {
      auto quarter = spread.begin() + static_cast<long>(3 * spread.size() / 4);
      std::nth_element(spread.begin(), quarter, spread.end());
      limit = *quarter;
    } else {
      std::nth_element(spread.begin(), mid, spread.end());
      limit = trim_sigmas * std::max(1.4826 * *mid, 1e-9);
    }
    kept.clear();
    for (std::size_t i = 0; i < points.size(); ++i)
      if (std::abs(r[i] - median) <= limit) kept.push_back(points[i]);
    if (2 * kept.size() < points.size()) break;
    ReferenceSurface refit = fitReferenceSurface(kept, outside, kind);
    if (!refit.plane.valid) break;
    s = refit;
  }
  return s;
}

}  // namespace dingdent::classification
