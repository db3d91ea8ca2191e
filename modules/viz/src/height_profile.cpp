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

namespace {

// The deformation's frame and scale: its normal n with an in-plane basis e1, e2, its box
// (with a small margin), its half-width w, and the radius of the surface around it that the
// plane's offset is read on.
struct ProfileFrame {
  Eigen::Vector3d c, n, e1, e2, lo, hi;
  double w = 1.0, ring = 2.0;
  bool inBox(const Eigen::Vector3d& p) const {
    const Eigen::Vector3d margin = Eigen::Vector3d::Constant(1e-3);
    return (p.array() >= (lo - margin).array()).all() && (p.array() <= (hi + margin).array()).all();
  }
};

ProfileFrame frameOf(const report::Deformation& d) {
  ProfileFrame f;
  f.c = d.centroid;
  f.n = d.normal.norm() > 1e-12 ? d.normal.normalized() : Eigen::Vector3d::UnitZ();
  f.e1 = f.n.unitOrthogonal();
  f.e2 = f.n.cross(f.e1);
  f.lo = d.bbox_min;
  f.hi = d.bbox_max;
  const double box_extent = std::max({std::abs((f.hi - f.lo).dot(f.e1)), std::abs((f.hi - f.lo).dot(f.e2)), 0.0});
  f.w = std::max({d.width_mm, d.height_mm, 0.5 * box_extent, 1.0});
  f.ring = std::max(2.0 * f.w, 0.75 * (f.hi - f.lo).norm());
  return f;
}

// The plane's offset along n: the median height of the surrounding surface (outside the box,
// within the ring; all vertices within the ring when fewer than 8 are outside the box).
double planeOffset(const geometry::TriangleMesh& mesh, const ProfileFrame& f) {
  std::vector<double> around, near;
  for (const auto& v : mesh.vertices) {
    const Eigen::Vector3d p = v.cast<double>() - f.c;
    const double along = p.dot(f.n);
    const double radial = (p - along * f.n).norm();
    if (radial > f.ring) continue;
    near.push_back(along);
    if (!f.inBox(v.cast<double>())) around.push_back(along);
  }
  std::vector<double>& basis = around.size() >= 8 ? around : near;
  double offset = 0.0;
  if (!basis.empty()) {
    std::nth_element(basis.begin(), basis.begin() + basis.size() / 2, basis.end());
    offset = basis[basis.size() / 2];
  }
  return offset;
}

// The width direction: the principal axis in the plane of the vertices in the box, weighted
// by their squared height (the box's longer side when nothing deviates). Unit length, with a
// stable sign: along the world axis it is most aligned with, positively.
Eigen::Vector3d widthDirection(const geometry::TriangleMesh& mesh, const ProfileFrame& f, double offset) {
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  double wsum = 0.0;
  for (const auto& v : mesh.vertices) {
    const Eigen::Vector3d pv = v.cast<double>();
    if (!f.inBox(pv)) continue;
    const Eigen::Vector3d p = pv - f.c;
    const double h = p.dot(f.n) - offset;
    const Eigen::Vector2d q(p.dot(f.e1), p.dot(f.e2));
    cov += h * h * q * q.transpose();
    wsum += h * h;
  }
  Eigen::Vector3d u;
  if (wsum > 1e-12) {
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov / wsum);
    const Eigen::Vector2d major = eig.eigenvectors().col(1);
    u = major.x() * f.e1 + major.y() * f.e2;
  } else {
    u = std::abs((f.hi - f.lo).dot(f.e1)) >= std::abs((f.hi - f.lo).dot(f.e2)) ? f.e1 : f.e2;
  }
  int axis = 0;
  u.cwiseAbs().maxCoeff(&axis);
  if (u[axis] < 0) u = -u;
  u.normalize();
  return u;
}

// A triangle in the profile's frame: corners (along the line, across it) and heights.
struct Tri {
  Eigen::Vector2d a, b, cc;
  double ha, hb, hc;
};

// Candidate triangles: those the line (across = 0, along within +-L) may cross.
std::vector<Tri> trianglesNearLine(const geometry::TriangleMesh& mesh, const HeightProfileResult& out,
                                   const Eigen::Vector3d& v_dir, double L) {
  const Eigen::Vector3d& u = out.direction;
  const Eigen::Vector3d& n = out.normal;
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
  return tris;
}

// The surface's height at t along the line, interpolated in the triangle holding it (false
// where none does); on a folded surface, the sheet nearest the plane.
bool heightAt(const std::vector<Tri>& tris, double t, double& best) {
  const Eigen::Vector2d q(t, 0.0);
  bool found = false;
  best = 0.0;
  for (const auto& tri : tris) {
    const Eigen::Vector2d e0 = tri.b - tri.a, e1_ = tri.cc - tri.a, r = q - tri.a;
    const double det = e0.x() * e1_.y() - e0.y() * e1_.x();
    if (std::abs(det) < 1e-12) continue;
    const double beta = (r.x() * e1_.y() - r.y() * e1_.x()) / det;
    const double gamma = (e0.x() * r.y() - e0.y() * r.x()) / det;
    if (beta < -1e-9 || gamma < -1e-9 || beta + gamma > 1 + 1e-9) continue;
    const double h = (1 - beta - gamma) * tri.ha + beta * tri.hb + gamma * tri.hc;
    if (!found || std::abs(h) < std::abs(best)) best = h;
    found = true;
  }
  return found;
}

// The point on the surface above t along the line: the height of the sample nearest t.
Eigen::Vector3d lifted(const HeightProfileResult& out, double t) {
  double h = 0.0, dist = 1e300;
  for (const auto& s : out.samples)
    if (std::abs(s.t - t) < dist) dist = std::abs(s.t - t), h = s.height;
  return out.origin + t * out.direction + h * out.normal;
}

}  // namespace

void HeightProfile::compute(HeightProfileResult& out) const {
  if (!mesh_ || mesh_->triangles.empty()) throw InputError("height profile", "there is no mesh to sample");
  const auto& mesh = *mesh_;
  const ProfileFrame f = frameOf(deformation_);
  const double offset = planeOffset(mesh, f);
  const Eigen::Vector3d u = widthDirection(mesh, f, offset);
  const Eigen::Vector3d v_dir = f.n.cross(u);

  out = HeightProfileResult{};
  out.normal = f.n;
  out.direction = u;
  out.plane_offset = offset;
  out.origin = f.c + offset * f.n;
  out.half_length = extent_ * f.w;
  const double L = out.half_length;

  const std::vector<Tri> tris = trianglesNearLine(mesh, out, v_dir, L);
  const int count = std::max(2, samples_);
  for (int i = 0; i < count; ++i) {
    const double t = -L + 2.0 * L * i / (count - 1);
    double h = 0.0;
    if (heightAt(tris, t, h)) out.samples.push_back({t, h});
  }
  out.start = lifted(out, -L);
  out.end = lifted(out, L);
}

}  // namespace dingdent::viz
