#include "dingdent/synth/model_height_field.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <map>
#include <mutex>
#include <sstream>

#include "dingdent/common/error.h"
#include "dingdent/common/log.h"

namespace dingdent::synth {
namespace {

// Two-pass chamfer distance (steps 1 and sqrt 2, times the node spacing g) from every node to
// the nearest seed: the uncovered nodes, or with `to_covered` the covered ones.
std::vector<float> chamferDistance(const std::vector<std::uint8_t>& covered, int nx, int ny, double g, bool to_covered) {
  const float big = 1.0e4f, d1 = static_cast<float>(g), d2 = static_cast<float>(g * std::sqrt(2.0));
  std::vector<float> d(covered.size(), big);
  for (std::size_t q = 0; q < covered.size(); ++q)
    if ((covered[q] != 0) == to_covered) d[q] = 0.0f;
  auto at = [nx](int i, int j) { return static_cast<std::size_t>(j) * nx + i; };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      float& v = d[at(i, j)];
      if (i > 0) v = std::min(v, d[at(i - 1, j)] + d1);
      if (j > 0) v = std::min(v, d[at(i, j - 1)] + d1);
      if (i > 0 && j > 0) v = std::min(v, d[at(i - 1, j - 1)] + d2);
      if (i + 1 < nx && j > 0) v = std::min(v, d[at(i + 1, j - 1)] + d2);
    }
  for (int j = ny - 1; j >= 0; --j)
    for (int i = nx - 1; i >= 0; --i) {
      float& v = d[at(i, j)];
      if (i + 1 < nx) v = std::min(v, d[at(i + 1, j)] + d1);
      if (j + 1 < ny) v = std::min(v, d[at(i, j + 1)] + d1);
      if (i + 1 < nx && j + 1 < ny) v = std::min(v, d[at(i + 1, j + 1)] + d2);
      if (i > 0 && j + 1 < ny) v = std::min(v, d[at(i - 1, j + 1)] + d2);
    }
  return d;
}

constexpr float kEmpty = -std::numeric_limits<float>::infinity();
constexpr double kPhongAlpha = 0.75;  // Boubekeur & Alexa's shape factor
constexpr int kMaxSubdivision = 512;
constexpr double kJumpMm = 5.0;

// 1D Gaussian kernel of sigma (in nodes), radius 3 sigma.
std::vector<double> gaussianKernel(double sigma) {
  const int r = std::max(1, static_cast<int>(std::ceil(3.0 * sigma)));
  std::vector<double> k(2 * r + 1);
  for (int i = -r; i <= r; ++i) k[i + r] = std::exp(-0.5 * i * i / (sigma * sigma));
  return k;
}

// Catmull-Rom weights at t in [0, 1) for nodes -1, 0, 1, 2.
void catmullRom(double t, double w[4]) {
  const double t2 = t * t, t3 = t2 * t;
  w[0] = 0.5 * (-t3 + 2 * t2 - t);
  w[1] = 0.5 * (3 * t3 - 5 * t2 + 2);
  w[2] = 0.5 * (-3 * t3 + 4 * t2 + t);
  w[3] = 0.5 * (t3 - t2);
}

// The node lattice (row-major, x fastest): node (i, j) at corner + (i, j) g in the panel's xy.
struct Lattice {
  int nx = 0, ny = 0;
  Eigen::Vector2d corner = Eigen::Vector2d::Zero();
  double g = 1.0;
  std::size_t index(int i, int j) const { return static_cast<std::size_t>(j) * nx + i; }
  Eigen::Vector2d node(int i, int j) const { return corner + Eigen::Vector2d(i, j) * g; }
};

// The panel frame's rotation (model -> panel): x = up x outside, y = up made orthogonal to
// outside, z = outside.
Eigen::Matrix3d panelRotation(const ModelView& view, const std::string& where) {
  if (view.outside.norm() < 1e-9) throw InputError(where, "model outside must be a non-zero direction");
  const Eigen::Vector3d z = view.outside.normalized();
  Eigen::Vector3d y = view.up - view.up.dot(z) * z;
  if (y.norm() < 1e-6) throw InputError(where, "model up must not be parallel to outside");
  y.normalize();
  const Eigen::Vector3d x = y.cross(z);
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  rotation.row(0) = x.transpose();
  rotation.row(1) = y.transpose();
  rotation.row(2) = z.transpose();
  return rotation;
}

// Rasterize one flat sub-triangle (panel frame): every node inside it takes its height if higher.
void rasterize(const Lattice& grid, const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& d,
               std::vector<float>& z) {
  const double g = grid.g;
  const double area = (b.x() - a.x()) * (d.y() - a.y()) - (b.y() - a.y()) * (d.x() - a.x());
  if (std::abs(area) < 1e-12) return;
  const int i0 = std::max(0, static_cast<int>(std::ceil((std::min({a.x(), b.x(), d.x()}) - grid.corner.x()) / g)));
  const int i1 = std::min(grid.nx - 1, static_cast<int>(std::floor((std::max({a.x(), b.x(), d.x()}) - grid.corner.x()) / g)));
  const int j0 = std::max(0, static_cast<int>(std::ceil((std::min({a.y(), b.y(), d.y()}) - grid.corner.y()) / g)));
  const int j1 = std::min(grid.ny - 1, static_cast<int>(std::floor((std::max({a.y(), b.y(), d.y()}) - grid.corner.y()) / g)));
  const double eps = -1e-9;
  for (int j = j0; j <= j1; ++j)
    for (int i = i0; i <= i1; ++i) {
      const double px = grid.corner.x() + i * g, py = grid.corner.y() + j * g;
      const double wb = ((px - a.x()) * (d.y() - a.y()) - (py - a.y()) * (d.x() - a.x())) / area;
      const double wd = ((b.x() - a.x()) * (py - a.y()) - (b.y() - a.y()) * (px - a.x())) / area;
      const double wa = 1.0 - wb - wd;
      if (wa < eps || wb < eps || wd < eps) continue;
      const float h = static_cast<float>(wa * a.z() + wb * b.z() + wd * d.z());
      float& cell = z[grid.index(i, j)];
      if (h > cell) cell = h;
    }
}

// One model face (corners p, vertex normals n, panel frame) as a Phong-tessellated patch on an
// s x s barycentric grid of flat sub-triangles, each rasterized; `pts` is scratch.
void rasterizePhongPatch(const Lattice& grid, const Eigen::Vector3d p[3], const Eigen::Vector3d n[3], int s,
                         std::vector<Eigen::Vector3d>& pts, std::vector<float>& z) {
  auto phong = [&](double u, double v) {
    const double w = 1.0 - u - v;
    const Eigen::Vector3d q = w * p[0] + u * p[1] + v * p[2];
    Eigen::Vector3d proj = Eigen::Vector3d::Zero();
    const double bw[3] = {w, u, v};
    for (int k = 0; k < 3; ++k) proj += bw[k] * (q - (q - p[k]).dot(n[k]) * n[k]);
    return ((1.0 - kPhongAlpha) * q + kPhongAlpha * proj).eval();
  };
  pts.resize(static_cast<std::size_t>(s + 1) * (s + 2) / 2);
  auto id = [s](int a, int b) { return static_cast<std::size_t>(a) * (2 * s + 3 - a) / 2 + b; };  // row a, column b <= s - a
  for (int a = 0; a <= s; ++a)
    for (int b = 0; b <= s - a; ++b) pts[id(a, b)] = phong(static_cast<double>(b) / s, static_cast<double>(a) / s);
  for (int a = 0; a < s; ++a)
    for (int b = 0; b < s - a; ++b) {
      rasterize(grid, pts[id(a, b)], pts[id(a, b + 1)], pts[id(a + 1, b)], z);
      if (b + 1 < s - a) rasterize(grid, pts[id(a, b + 1)], pts[id(a + 1, b + 1)], pts[id(a + 1, b)], z);
    }
}

// The wanted parts' faces over the lattice, in the panel frame (rotation about c): each node
// takes the highest surface above it. Returns the number of faces drawn.
std::size_t rasterizeModel(const TriangleModel& model, const std::vector<int>& parts, const Eigen::Matrix3d& rotation,
                           const Eigen::Vector3d& c, const Lattice& grid, std::vector<float>& z) {
  std::vector<char> wanted(model.part_names.size(), 0);
  for (int p : parts) wanted[p] = 1;
  const Eigen::Vector2d lo = grid.corner, hi = grid.corner + Eigen::Vector2d((grid.nx - 1) * grid.g, (grid.ny - 1) * grid.g);
  std::size_t triangles = 0;
  std::vector<Eigen::Vector3d> pts;
  for (std::size_t f = 0; f < model.faces.size(); ++f) {
    if (!wanted[model.face_part[f]]) continue;
    Eigen::Vector3d p[3], n[3];
    for (int k = 0; k < 3; ++k) p[k] = rotation * (model.positions[model.faces[f][k]] - c);
    if (std::max({p[0].x(), p[1].x(), p[2].x()}) < lo.x() || std::min({p[0].x(), p[1].x(), p[2].x()}) > hi.x() ||
        std::max({p[0].y(), p[1].y(), p[2].y()}) < lo.y() || std::min({p[0].y(), p[1].y(), p[2].y()}) > hi.y())
      continue;
    const Eigen::Vector3d face_n = (p[1] - p[0]).cross(p[2] - p[0]);
    if (face_n.norm() < 1e-12) continue;
    ++triangles;
    const Eigen::Vector3d fn = face_n.normalized();
    for (int k = 0; k < 3; ++k) {
      n[k] = rotation * model.normals[model.faces[f][k]].cast<double>();
      // A vertex normal far off its face (a hard edge shared by an averaged normal, or none):
      // the face's plane instead, so the patch does not bulge.
      if (n[k].norm() < 0.5 || std::abs(n[k].dot(fn)) < 0.5) n[k] = fn;
    }
    const double edge = std::max({(p[1] - p[0]).norm(), (p[2] - p[1]).norm(), (p[0] - p[2]).norm()});
    const int s = std::clamp(static_cast<int>(std::ceil(edge / grid.g)), 1, kMaxSubdivision);
    rasterizePhongPatch(grid, p, n, s, pts, z);
  }
  return triangles;
}

// Uncovered nodes take their nearest covered neighbour's height (breadth first), so the
// interpolation is defined everywhere; the sheet itself stops at the coverage edge.
void fillUncovered(const Lattice& grid, const std::vector<std::uint8_t>& covered, std::vector<float>& z) {
  std::deque<std::size_t> queue;
  for (std::size_t k = 0; k < z.size(); ++k)
    if (covered[k]) queue.push_back(k);
  while (!queue.empty()) {
    const std::size_t k = queue.front();
    queue.pop_front();
    const int i = static_cast<int>(k % grid.nx), j = static_cast<int>(k / grid.nx);
    const int di[4] = {1, -1, 0, 0}, dj[4] = {0, 0, 1, -1};
    for (int e = 0; e < 4; ++e) {
      const int a = i + di[e], b = j + dj[e];
      if (a < 0 || b < 0 || a >= grid.nx || b >= grid.ny) continue;
      float& cell = z[grid.index(a, b)];
      if (cell == kEmpty) {
        cell = z[k];
        queue.push_back(grid.index(a, b));
      }
    }
  }
}

// The light Gaussian of sigma (in nodes), normalized over covered nodes (separable).
void smoothCovered(const Lattice& grid, const std::vector<std::uint8_t>& covered, double sigma, std::vector<float>& z) {
  const std::vector<double> k = gaussianKernel(sigma);
  const int r = static_cast<int>(k.size() / 2);
  std::vector<double> num(z.size()), den(z.size());
  for (int j = 0; j < grid.ny; ++j)
    for (int i = 0; i < grid.nx; ++i) {
      double sn = 0.0, sd = 0.0;
      for (int o = -r; o <= r; ++o) {
        const int a = std::clamp(i + o, 0, grid.nx - 1);
        const double w = covered[grid.index(a, j)] ? k[o + r] : 0.0;
        sn += w * z[grid.index(a, j)];
        sd += w;
      }
      num[grid.index(i, j)] = sn;
      den[grid.index(i, j)] = sd;
    }
  for (int j = 0; j < grid.ny; ++j)
    for (int i = 0; i < grid.nx; ++i) {
      double sn = 0.0, sd = 0.0;
      for (int o = -r; o <= r; ++o) {
        const int b = std::clamp(j + o, 0, grid.ny - 1);
        sn += k[o + r] * num[grid.index(i, b)];
        sd += k[o + r] * den[grid.index(i, b)];
      }
      if (sd > 1e-12) z[grid.index(i, j)] = static_cast<float>(sn / sd);
    }
}

// Whether node (i, j) lies in the crop (half its size each way from the centre).
bool inCrop(const Lattice& grid, const Eigen::Vector2d& half_crop, int i, int j) {
  const Eigen::Vector2d q = grid.node(i, j);
  return std::abs(q.x()) <= half_crop.x() && std::abs(q.y()) <= half_crop.y();
}

// How much of a height field it is: the steepest slope and the layer jumps in the crop.
void measureShape(const Lattice& grid, const std::vector<std::uint8_t>& covered, const std::vector<float>& z,
                  const Eigen::Vector2d& half_crop, ModelHeightStats& stats) {
  const double g = grid.g;
  double max_slope = 0.0;
  for (int j = 1; j + 1 < grid.ny; ++j)
    for (int i = 1; i + 1 < grid.nx; ++i) {
      if (!inCrop(grid, half_crop, i, j) || !covered[grid.index(i, j)]) continue;
      const double gx = (z[grid.index(i + 1, j)] - z[grid.index(i - 1, j)]) / (2 * g);
      const double gy = (z[grid.index(i, j + 1)] - z[grid.index(i, j - 1)]) / (2 * g);
      max_slope = std::max(max_slope, std::hypot(gx, gy));
      if (std::abs(z[grid.index(i + 1, j)] - z[grid.index(i, j)]) > kJumpMm ||
          std::abs(z[grid.index(i, j + 1)] - z[grid.index(i, j)]) > kJumpMm)
        ++stats.jumps;
    }
  stats.max_slope_deg = std::atan(max_slope) * 180.0 / M_PI;
}

}  // namespace

ModelHeightField::ModelHeightField(const TriangleModel& model, const ModelView& view) : view_(view) {
  const std::string where = view.file;
  if (!(view.grid_mm > 0.0)) throw InputError(where, "model grid_mm must be positive");
  if (!(view.smoothing_mm >= 0.0)) throw InputError(where, "model smoothing_mm must not be negative");
  if (!(view.size_mm.x() > 0.0 && view.size_mm.y() > 0.0)) throw InputError(where, "model size_mm must be positive");
  const std::vector<int> parts = model.partIds(view.part);
  if (parts.empty()) throw InputError(where, "no part named '" + view.part + "'");
  rotation_ = panelRotation(view, where);

  // The grid: the crop plus a margin for the smoothing.
  const double g = view.grid_mm;
  const double margin = 3.0 * view.smoothing_mm + 3.0 * g + 2.0;
  const Eigen::Vector2d half = 0.5 * view.size_mm + Eigen::Vector2d::Constant(margin);
  // Counted in double first: a tiny grid_mm must be refused, not overflow an int.
  const double gx = std::ceil(2.0 * half.x() / g) + 1.0, gy = std::ceil(2.0 * half.y() / g) + 1.0;
  if (!(g > 0.0) || !std::isfinite(gx) || !std::isfinite(gy) || gx * gy > 4.0e7)
    throw InputError(where, "model crop of " + std::to_string(gx) + " x " + std::to_string(gy) +
                                " grid nodes is too large (raise grid_mm or shrink size_mm)");
  nx_ = static_cast<int>(gx);
  ny_ = static_cast<int>(gy);
  corner_ = -0.5 * Eigen::Vector2d((nx_ - 1) * g, (ny_ - 1) * g);
  z_.assign(static_cast<std::size_t>(nx_) * ny_, kEmpty);
  const Lattice grid{nx_, ny_, corner_, g};
  const Eigen::Vector3d c = view.center_mm;
  stats_.triangles += rasterizeModel(model, parts, rotation_, c, grid, z_);

  // Coverage inside the crop.
  const Eigen::Vector2d crop = 0.5 * view.size_mm;
  std::size_t in_crop = 0, hit = 0;
  covered_.assign(z_.size(), 0);
  for (int j = 0; j < ny_; ++j)
    for (int i = 0; i < nx_; ++i) {
      const bool c_ok = z_[index(i, j)] != kEmpty;
      covered_[index(i, j)] = c_ok;
      if (inCrop(grid, crop, i, j)) {
        ++in_crop;
        hit += c_ok;
      }
    }
  stats_.coverage = in_crop ? static_cast<double>(hit) / in_crop : 0.0;
  if (hit == 0) {
    std::ostringstream m;
    m << "no surface of part '" << view.part << "' in the crop (" << view.size_mm.x() << " x " << view.size_mm.y()
      << " mm around [" << c.x() << ", " << c.y() << ", " << c.z() << "])";
    throw InputError(where, m.str());
  }

  fillUncovered(grid, covered_, z_);
  if (view.smoothing_mm > 0.0) smoothCovered(grid, covered_, view.smoothing_mm / g, z_);

  // The origin on the surface above the crop centre (rotation_'s last row: the outside).
  const double h0 = height(Eigen::Vector2d::Zero());
  for (float& v : z_) v -= static_cast<float>(h0);
  origin_ = c + h0 * rotation_.row(2).transpose();

  // Distance to the nearest uncovered node (two-pass chamfer, 1 and sqrt 2), minus half a
  // node, so that the coverage edge lies halfway between a covered and an uncovered node; and
  // for ray marching, the other way round: from an uncovered node to the nearest covered one.
  distance_ = chamferDistance(covered_, nx_, ny_, g, false);
  for (float& v : distance_) v -= 0.5f * static_cast<float>(g);
  gap_ = chamferDistance(covered_, nx_, ny_, g, true);
  measureShape(grid, covered_, z_, crop, stats_);
}

double ModelHeightField::at(int i, int j) const {
  return z_[index(std::clamp(i, 0, nx_ - 1), std::clamp(j, 0, ny_ - 1))];
}

double ModelHeightField::height(const Eigen::Vector2d& xy) const {
  const double fx = (xy.x() - corner_.x()) / view_.grid_mm, fy = (xy.y() - corner_.y()) / view_.grid_mm;
  const int i = static_cast<int>(std::floor(fx)), j = static_cast<int>(std::floor(fy));
  double wx[4], wy[4];
  catmullRom(fx - i, wx);
  catmullRom(fy - j, wy);
  double h = 0.0;
  for (int b = 0; b < 4; ++b) {
    double row = 0.0;
    for (int a = 0; a < 4; ++a) row += wx[a] * at(i - 1 + a, j - 1 + b);
    h += wy[b] * row;
  }
  return h;
}

double ModelHeightField::uncoveredDistance(const Eigen::Vector2d& xy) const {
  // Outside the grid: at least the way back to it. Chamfer distances overstate the straight
  // line by up to 8%, hence the 0.9; a node's worth more covers the interpolation.
  const Eigen::Vector2d lo = corner_, hi = corner_ + Eigen::Vector2d(nx_ - 1, ny_ - 1) * view_.grid_mm;
  const Eigen::Vector2d clamped = xy.cwiseMax(lo).cwiseMin(hi);
  const double outside = (xy - clamped).norm();
  const int i = static_cast<int>(std::lround((clamped.x() - corner_.x()) / view_.grid_mm));
  const int j = static_cast<int>(std::lround((clamped.y() - corner_.y()) / view_.grid_mm));
  const double inside = 0.9 * gap_[index(std::clamp(i, 0, nx_ - 1), std::clamp(j, 0, ny_ - 1))] - 1.5 * view_.grid_mm;
  return std::max(0.0, outside + std::max(0.0, inside));
}

double ModelHeightField::coverageDistance(const Eigen::Vector2d& xy) const {
  const double fx = (xy.x() - corner_.x()) / view_.grid_mm, fy = (xy.y() - corner_.y()) / view_.grid_mm;
  const int i = static_cast<int>(std::floor(fx)), j = static_cast<int>(std::floor(fy));
  const double tx = fx - i, ty = fy - j;
  auto d = [&](int a, int b) {
    if (a < 0 || b < 0 || a >= nx_ || b >= ny_) return -0.5 * view_.grid_mm;
    return static_cast<double>(distance_[index(a, b)]);
  };
  return (1 - ty) * ((1 - tx) * d(i, j) + tx * d(i + 1, j)) + ty * ((1 - tx) * d(i, j + 1) + tx * d(i + 1, j + 1));
}

bool ModelHeightField::covered(const Eigen::Vector2d& xy) const { return coverageDistance(xy) >= 0.0; }

ModelHeightField::ConstPtr loadModelHeightField(const ModelView& view_in) {
  static std::mutex mutex;
  static std::map<std::string, std::shared_ptr<const TriangleModel>> cache;
  ModelView view = view_in;
  const std::string path = resolveDataFile(view.file).string();
  view.file = path;
  std::shared_ptr<const TriangleModel> model;
  {
    std::lock_guard<std::mutex> lock(mutex);
    auto it = cache.find(path);
    if (it == cache.end()) it = cache.emplace(path, std::make_shared<const TriangleModel>(readNpzModel(path))).first;
    model = it->second;
  }
  // The corpus checks a crop, then realises the scene with the same crop: keep the last field.
  static ModelHeightField::ConstPtr last;
  auto sameView = [&view](const ModelView& v) {
    return v.file == view.file && v.part == view.part && v.outside == view.outside && v.up == view.up &&
           v.center_mm == view.center_mm && v.size_mm == view.size_mm && v.grid_mm == view.grid_mm &&
           v.smoothing_mm == view.smoothing_mm;
  };
  {
    std::lock_guard<std::mutex> lock(mutex);
    if (last && sameView(last->view())) return last;
  }
  auto field = std::make_shared<const ModelHeightField>(*model, view);
  {
    std::lock_guard<std::mutex> lock(mutex);
    last = field;
  }
  const ModelHeightStats& s = field->stats();
  std::ostringstream m;
  m.precision(3);
  m << "model " << std::filesystem::path(path).filename().string() << " part '" << view.part << "': " << s.triangles
    << " triangles in the " << view.size_mm.x() << " x " << view.size_mm.y() << " mm crop, " << 100.0 * s.coverage
    << "% covered, steepest " << s.max_slope_deg << " deg, " << s.jumps << " layer jumps";
  log::detail(m.str());
  return field;
}

}  // namespace dingdent::synth
