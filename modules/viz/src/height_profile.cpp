#include "dingdent/viz/height_profile.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>

#include "dingdent/common/error.h"

namespace dingdent::viz {

double HeightProfileResult::extreme() const {
  double e = 0.0;
  for (const auto& s : samples)
    if (std::abs(s.height) > std::abs(e)) e = s.height;
  return e;
}

void HeightProfile::compute(HeightProfileResult& out) const {
  if (!mesh_ || mesh_->triangles.empty()) throw InputError("height profile", "there is no mesh to sample");
  const auto& mesh = *mesh_;
  const auto& d = deformation_;
  const Eigen::Vector3d c = d.centroid;
  Eigen::Vector3d n = d.normal.norm() > 1e-12 ? d.normal.normalized() : Eigen::Vector3d::UnitZ();
  // An in-plane basis.
  Eigen::Vector3d e1 = n.unitOrthogonal();
  Eigen::Vector3d e2 = n.cross(e1);

  const Eigen::Vector3d lo = d.bbox_min, hi = d.bbox_max;
  const double box_extent = std::max({std::abs((hi - lo).dot(e1)), std::abs((hi - lo).dot(e2)), 0.0});
  const double w = std::max({d.width_mm, d.height_mm, 0.5 * box_extent, 1.0});
  const double ring = std::max(2.0 * w, 0.75 * (hi - lo).norm());
  const Eigen::Vector3d margin = Eigen::Vector3d::Constant(1e-3);
  auto inBox = [&](const Eigen::Vector3d& p) {
    return (p.array() >= (lo - margin).array()).all() && (p.array() <= (hi + margin).array()).all();
  };

  // The plane's offset: median height of the surrounding surface.
  std::vector<double> around, near;
  for (const auto& v : mesh.vertices) {
    const Eigen::Vector3d p = v.cast<double>() - c;
    const double along = p.dot(n);
    const double radial = (p - along * n).norm();
    if (radial > ring) continue;
    near.push_back(along);
    if (!inBox(v.cast<double>())) around.push_back(along);
  }
  std::vector<double>& basis = around.size() >= 8 ? around : near;
  double offset = 0.0;
  if (!basis.empty()) {
    std::nth_element(basis.begin(), basis.begin() + basis.size() / 2, basis.end());
    offset = basis[basis.size() / 2];
  }

  // The width direction: principal axis of the deviating vertices in the plane.
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  double wsum = 0.0;
  for (const auto& v : mesh.vertices) {
    const Eigen::Vector3d pv = v.cast<double>();
    if (!inBox(pv)) continue;
    const Eigen::Vector3d p = pv - c;
    const double h = p.dot(n) - offset;
    const Eigen::Vector2d q(p.dot(e1), p.dot(e2));
    cov += h * h * q * q.transpose();
    wsum += h * h;
  }
  Eigen::Vector3d u;
  if (wsum > 1e-12) {
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov / wsum);
    const Eigen::Vector2d major = eig.eigenvectors().col(1);
    u = major.x() * e1 + major.y() * e2;
  } else {
    u = std::abs((hi - lo).dot(e1)) >= std::abs((hi - lo).dot(e2)) ? e1 : e2;
  }
  // A stable sign: point along the world axis it is most aligned with, positively.
  int axis = 0;
  u.cwiseAbs().maxCoeff(&axis);
  if (u[axis] < 0) u = -u;
  u.normalize();
  const Eigen::Vector3d v_dir = n.cross(u);

  out = HeightProfileResult{};
  out.normal = n;
  out.direction = u;
  out.plane_offset = offset;
  out.origin = c + offset * n;
  out.half_length = extent_ * w;
  const double L = out.half_length;

  // Candidate triangles: those near the line in the plane.
  struct Tri {
    Eigen::Vector2d a, b, cc;
    double ha, hb, hc;
  };
  std::vector<Tri> tris;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    Tri tri;
    Eigen::Vector2d* q[3] = {&tri.a, &tri.b, &tri.cc};
    double* h[3] = {&tri.ha, &tri.hb, &tri.hc};
    double vmin = 1e300, vmax = -1e300, tmin = 1e300, tmax = -1e300;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d p = mesh.vertices[static_cast<std::size_t>(mesh.triangles[t][k])].cast<double>() - out.origin;
      *q[k] = {p.dot(u), p.dot(v_dir)};
      *h[k] = p.dot(n);
      vmin = std::min(vmin, q[k]->y());
      vmax = std::max(vmax, q[k]->y());
      tmin = std::min(tmin, q[k]->x());
      tmax = std::max(tmax, q[k]->x());
    }
    if (vmin > 0 || vmax < 0 || tmax < -L || tmin > L) continue;
    tris.push_back(tri);
  }
  const int count = std::max(2, samples_);
  for (int i = 0; i < count; ++i) {
    const double t = -L + 2.0 * L * i / (count - 1);
    const Eigen::Vector2d q(t, 0.0);
    bool found = false;
    double best = 0.0;
    for (const auto& tri : tris) {
      const Eigen::Vector2d e0 = tri.b - tri.a, e1_ = tri.cc - tri.a, r = q - tri.a;
      const double det = e0.x() * e1_.y() - e0.y() * e1_.x();
      if (std::abs(det) < 1e-12) continue;
      const double beta = (r.x() * e1_.y() - r.y() * e1_.x()) / det;
      const double gamma = (e0.x() * r.y() - e0.y() * r.x()) / det;
      if (beta < -1e-9 || gamma < -1e-9 || beta + gamma > 1 + 1e-9) continue;
      const double h = (1 - beta - gamma) * tri.ha + beta * tri.hb + gamma * tri.hc;
      if (!found || std::abs(h) < std::abs(best)) best = h;  // folded surface: the sheet nearest the plane
      found = true;
    }
    if (found) out.samples.push_back({t, best});
  }
  auto lifted = [&](double t) {
    double h = 0.0, dist = 1e300;
    for (const auto& s : out.samples)
      if (std::abs(s.t - t) < dist) dist = std::abs(s.t - t), h = s.height;
    return out.origin + t * u + h * n;
  };
  out.start = lifted(-L);
  out.end = lifted(L);
}

}  // namespace dingdent::viz
