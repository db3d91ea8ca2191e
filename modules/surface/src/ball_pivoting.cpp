#include "dingdent/surface/ball_pivoting.h"

#include <pcl/PolygonMesh.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <string>

#ifdef __SSE2__
#include <emmintrin.h>
#endif

#include "dingdent/common/error.h"
#include "dingdent/common/log.h"
#include "dingdent/geometry/pcl_conversion.h"
#include "parallel.h"
#include "spatial_grid.h"

namespace dingdent::surface {
namespace {

using detail::SpatialGrid;
using Vec3 = Eigen::Vector3d;
constexpr std::uint32_t kNone = 0xffffffffu;
constexpr double kTwoPi = 6.283185307179586476925286766559;
// Grid cell edge as a multiple of the ball radius (the ball's diameter). Cells of 0.7 to 2 radii
// measured within noise of each other on the 1 M panel; 2 keeps seed and pivot boxes at 2-3 cells.
constexpr double kCellPerRadius = 2.0;


struct Bounds {
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 hi = Vec3::Constant(-std::numeric_limits<double>::infinity());
  void add(const float* p) {
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], double(p[k]));
      hi[k] = std::max(hi[k], double(p[k]));
    }
  }
};

inline Vec3 load(const float* p) { return Vec3(p[0], p[1], p[2]); }

// Centre of the r-ball through p0, p1, p2 on the side of (p1-p0) x (p2-p0). False when the
// points are (nearly) collinear or their circumradius exceeds r.
inline bool ballCenter(const Vec3& p0, const Vec3& p1, const Vec3& p2, double r2, Vec3& center) {
  const Vec3 u = p1 - p0, v = p2 - p0;
  const Vec3 w = u.cross(v);
  const double w2 = w.squaredNorm();
  const double uu = u.squaredNorm(), vv = v.squaredNorm();
  if (!(w2 > 1e-12 * uu * vv)) return false;
  const Vec3 cc = (uu * v.cross(w) + vv * w.cross(u)) / (2.0 * w2);  // circumcentre - p0
  double h2 = r2 - cc.squaredNorm();
  if (h2 < 0.0) {
    if (h2 < -1e-10 * r2) return false;
    h2 = 0.0;
  }
  center = p0 + cc + std::sqrt(h2 / w2) * w;
  return true;
}

enum EdgeState : std::uint8_t { kActive = 0, kBoundary = 1, kFrozen = 2, kInner = 3 };

// An edge of the mesh, directed as in the first triangle that made it: (a, b, opp).
struct Edge {
  std::uint32_t a, b, opp;
  std::uint32_t next_a, next_b;  // next edge in a's and b's incident lists
  std::uint8_t state;
};

// Read-mostly data of one radius pass, shared by all fronts.
struct Pass {
  const float* pos = nullptr;  // 3 per point, internal order
  const float* nrm = nullptr;  // unit normals
  std::uint32_t n = 0;
  const SpatialGrid* grid = nullptr;
  double r = 0.0, r2 = 0.0;
  double cos_max = 0.0;        // normal compatibility: dot(face, normal) > cos_max * |face|
  // Per-vertex state, written only by the front owning the vertex.
  std::uint32_t* vfirst = nullptr;  // first incident edge, kNone when unused
  std::int32_t* vopen = nullptr;    // incident edges that are not inner
  // Seed search already failed at this radius: 1, or 2 when a neighbour of another slab was
  // left out (only those are worth a retry over the whole cloud).
  std::uint8_t* tried = nullptr;
};

// One growing mesh restricted to the vertex range [lo, hi). Triangles may only use vertices of
// the range; a pivot whose first hit lies outside freezes its edge.
class Front {
public:
  Front(const Pass* pass, std::uint32_t lo, std::uint32_t hi) : p_(pass), lo_(lo), hi_(hi) {}

  std::vector<Edge> edges;
  std::vector<std::array<std::uint32_t, 3>> triangles;
  std::size_t seeds = 0;

  void setPass(const Pass* pass) { p_ = pass; }
  void setRange(std::uint32_t lo, std::uint32_t hi) { lo_ = lo; hi_ = hi; }
  // Threads for the candidate search of grow(); 1 inside the parallel slabs.
  void setParallel(const detail::Parallel* par) { par_ = par; }
  void push(std::uint32_t e) { queue_.push_back(e); }

  // Seeds at every untried unused vertex of the range, growing the front after each.
  void seedAndGrow() {
    if (par_) {
      seedAndGrowParallel(*par_);
      return;
    }
    for (std::uint32_t v = lo_; v < hi_; ++v) {
      if (p_->vfirst[v] != kNone || p_->tried[v]) continue;
      bool left_out = false;
      const bool seeded = trySeed(v, left_out);
      p_->tried[v] = left_out ? 2 : 1;
      if (seeded) {
        ++seeds;
        grow();
      }
    }
  }

  // Seeds over the whole cloud (stitching, larger radii), the search run in parallel: every
  // untried unused vertex gets its seed triangle against the state at the start; then, in
  // vertex order, a vertex still unused takes its triangle when the three points are still
  // unused, searches again when they are not, and the front grows after each seed. Always this
  // way for the whole-cloud front, whatever the thread count, so the result does not depend on it.
  void seedAndGrowParallel(const detail::Parallel& par) {
    std::vector<std::uint32_t> todo;
    for (std::uint32_t v = lo_; v < hi_; ++v)
      if (p_->vfirst[v] == kNone && !p_->tried[v]) todo.push_back(v);
    std::vector<std::array<std::uint32_t, 3>> found(todo.size());
    std::vector<std::uint8_t> ok(todo.size(), 0);
    par.forEach(static_cast<std::int64_t>(todo.size()), 16, [&](std::int64_t i) {
      thread_local std::vector<std::pair<double, std::uint32_t>> scratch;
      bool left_out = false;
      ok[i] = findSeed(todo[i], left_out, scratch, found[i]) ? 1 : 0;
    });
    for (std::size_t i = 0; i < todo.size(); ++i) {
      const std::uint32_t v = todo[i];
      if (p_->vfirst[v] != kNone || p_->tried[v]) continue;
      p_->tried[v] = 1;
      if (!ok[i]) continue;
      const auto& t = found[i];
      bool seeded = false;
      if (p_->vfirst[t[1]] == kNone && p_->vfirst[t[2]] == kNone) {
        addSeed(t);
        seeded = true;
      } else {
        bool left_out = false;
        seeded = trySeed(v, left_out);
      }
      if (seeded) {
        ++seeds;
        grow();
      }
    }
  }

  // The same FIFO growth with the candidate search of every queued edge run in parallel
  // (rounds: the edges queued when the round starts). Candidates only get fewer as vertices
  // turn inner, so a precomputed first touch is still the first touch unless that vertex
  // itself turned inner meanwhile; then it is searched again. The result equals grow()'s.
  void growParallel(const detail::Parallel& par) {
    std::vector<std::uint32_t> round, best;
    while (true) {
      round.clear();
      for (std::size_t i = head_; i < queue_.size(); ++i)
        if (edges[queue_[i]].state == kActive) round.push_back(queue_[i]);
      queue_.clear();
      head_ = 0;
      if (round.empty()) break;
      best.resize(round.size());
      const auto count = static_cast<std::int64_t>(round.size());
      par.forEach(count >= 128 ? count : 0, 16, [&](std::int64_t i) { best[i] = findCandidate(round[i]); });
      if (count < 128)
        for (std::int64_t i = 0; i < count; ++i) best[i] = findCandidate(round[i]);
      for (std::size_t i = 0; i < round.size(); ++i) {
        const std::uint32_t e = round[i];
        if (edges[e].state != kActive) continue;
        std::uint32_t k = best[i];
        if (k != kNone && inRange(k) && isInner(k)) k = findCandidate(e);
        apply(e, k);
      }
    }
  }

  void grow() {
    if (par_ && par_->threads() > 1) {
      growParallel(*par_);
      return;
    }
    while (head_ < queue_.size()) {
      const std::uint32_t e = queue_[head_++];
      if (edges[e].state == kActive) pivot(e);
    }
    queue_.clear();
    head_ = 0;
  }

private:
  bool inRange(std::uint32_t v) const { return v >= lo_ && v < hi_; }
  Vec3 P(std::uint32_t v) const { return load(p_->pos + 3 * std::size_t(v)); }
  Vec3 N(std::uint32_t v) const { return load(p_->nrm + 3 * std::size_t(v)); }
  bool compatible(const Vec3& w, double wnorm, std::uint32_t v) const {
    return w.dot(N(v)) > p_->cos_max * wnorm;
  }

  std::uint32_t nextOf(std::uint32_t e, std::uint32_t v) const {
    return edges[e].a == v ? edges[e].next_a : edges[e].next_b;
  }
  std::uint32_t findEdge(std::uint32_t u, std::uint32_t w) const {
    for (std::uint32_t e = p_->vfirst[u]; e != kNone; e = nextOf(e, u)) {
      const Edge& x = edges[e];
      if ((x.a == u && x.b == w) || (x.a == w && x.b == u)) return e;
    }
    return kNone;
  }
  void newEdge(std::uint32_t a, std::uint32_t b, std::uint32_t opp) {
    const auto id = static_cast<std::uint32_t>(edges.size());
    edges.push_back({a, b, opp, p_->vfirst[a], p_->vfirst[b], kActive});
    p_->vfirst[a] = id;
    p_->vfirst[b] = id;
    ++p_->vopen[a];
    ++p_->vopen[b];
    queue_.push_back(id);
  }
  void closeEdge(std::uint32_t e) {
    edges[e].state = kInner;
    --p_->vopen[edges[e].a];
    --p_->vopen[edges[e].b];
  }
  bool isInner(std::uint32_t v) const { return p_->vfirst[v] != kNone && p_->vopen[v] == 0; }

  bool trySeed(std::uint32_t v, bool& left_out) {
    std::array<std::uint32_t, 3> tri;
    if (!findSeed(v, left_out, nb_, tri)) return false;
    addSeed(tri);
    return true;
  }

  void addSeed(const std::array<std::uint32_t, 3>& t) {
    triangles.push_back(t);
    newEdge(t[0], t[1], t[2]);
    newEdge(t[1], t[2], t[0]);
    newEdge(t[2], t[0], t[1]);
  }

  // A seed triangle (v, x, y) of unused points: normal-compatible, its r-ball on the normals'
  // side empty. Reads the state only (nb is the caller's scratch buffer).
  bool findSeed(std::uint32_t v, bool& left_out, std::vector<std::pair<double, std::uint32_t>>& nb,
                std::array<std::uint32_t, 3>& tri) const {
    const Vec3 pv = P(v);
    const double r = p_->r, r2 = p_->r2;
    const double dup2 = 1e-12 * r2;
    nb.clear();
    p_->grid->forEachInBox(pv - Vec3::Constant(2 * r), pv + Vec3::Constant(2 * r),
                           [&](std::uint32_t id, const float* q) {
                             if (id == v) return;
                             const double d2 = (load(q) - pv).squaredNorm();
                             if (d2 > 4 * r2 || d2 <= dup2) return;
                             if (!inRange(id)) {
                               left_out = true;
                               return;
                             }
                             if (p_->vfirst[id] != kNone) return;
                             nb.emplace_back(d2, id);
                           });
    if (nb.size() < 2) return false;
    const std::size_t k = std::min<std::size_t>(nb.size(), 16);
    std::partial_sort(nb.begin(), nb.begin() + k, nb.end());
    const Vec3 nv = N(v);
    for (std::size_t i = 0; i < k; ++i)
      for (std::size_t j = i + 1; j < k; ++j) {
        std::uint32_t x = nb[i].second, y = nb[j].second;
        Vec3 px = P(x), py = P(y);
        Vec3 w = (px - pv).cross(py - pv);
        if (w.dot(nv) < 0.0) {
          std::swap(x, y);
          std::swap(px, py);
          w = -w;
        }
        const double wn = w.norm();
        if (!(wn > 0.0) || !compatible(w, wn, v) || !compatible(w, wn, x) || !compatible(w, wn, y)) continue;
        Vec3 c;
        if (!ballCenter(pv, px, py, r2, c)) continue;
        const double inside2 = r2 * (1.0 - 1e-7);
        bool empty = true;
        p_->grid->forEachInBox(c - Vec3::Constant(r), c + Vec3::Constant(r), [&](std::uint32_t id, const float* q) {
          if (!empty || id == v || id == x || id == y) return;
          if ((load(q) - c).squaredNorm() < inside2) empty = false;
        });
        if (!empty) continue;
        tri = {v, x, y};
        return true;
      }
    return false;
  }

  void pivot(std::uint32_t eid) { apply(eid, findCandidate(eid)); }

  // The first point the ball touches when it pivots around edge e (a -> b of triangle
  // (a, b, opp)) away from opp, among points that are not inner vertices and whose triangle
  // (b, a, k) agrees with the normals; kNone when there is none. Reads the state only.
  std::uint32_t findCandidate(std::uint32_t eid) const {
    const Edge e = edges[eid];
    const std::uint32_t a = e.a, b = e.b, o = e.opp;
    const double r = p_->r, r2 = p_->r2;
    const Vec3 pa = P(a), pb = P(b), po = P(o);
    Vec3 c0;
    if (!ballCenter(pa, pb, po, r2, c0)) return kNone;
    const Vec3 m = 0.5 * (pa + pb);
    const Vec3 ev = pb - pa;
    const double el = ev.norm();
    const Vec3 u = ev / el;
    Vec3 v0 = c0 - m;
    v0 -= u * u.dot(v0);
    const double rho2 = r2 - 0.25 * el * el;
    if (!(rho2 > 0.0)) return kNone;
    // The ball's centre stays on the circle of radius rho around m in the plane normal to the
    // edge; a point it can touch lies within r of that circle (a torus): |(k-m).u| <= r and
    // |k-m| <= r + rho. The box is the torus's bounding box.
    const double rho = std::sqrt(rho2);
    const double reach = r + rho;
    const double reach2 = reach * reach;
    Vec3 half;
    for (int i = 0; i < 3; ++i) half[i] = r * std::abs(u[i]) + reach * std::sqrt(std::max(0.0, 1.0 - u[i] * u[i]));
    const Vec3 na = N(a), nb = N(b);
    const Vec3 ba = pa - pb;
    const double baba = ba.squaredNorm();
    const double cos_max = p_->cos_max;
    const double four_r2 = 4.0 * r2;
    // Pseudo-angle of the rotation from v0 (monotone in the angle, in [0, 4)): the centres
    // all lie on the same circle, so (cos, sin) are scaled alike by rho^2.
    const double inv_scale = 1.0 / std::max(v0.squaredNorm(), 1e-300);
    const Vec3 uxv0 = u.cross(v0);  // sin term: u.(v0 x vk) = (u x v0).vk

    double best = std::numeric_limits<double>::infinity();
    std::uint32_t best_k = kNone;
    // Most points of the box fail the reach tests: test them in float first (with a margin),
    // then exactly in double.
    const float mf[3] = {float(m.x()), float(m.y()), float(m.z())};
    const float uf[3] = {float(u.x()), float(u.y()), float(u.z())};
    const float reach2f = float(reach2 * (1.0 + 1e-4)) + 1e-6f, r2f = float(r2 * (1.0 + 1e-4)) + 1e-6f;
    auto consider = [&](std::uint32_t k, const float* q) {
      if (k == a || k == b || k == o) return;
      const bool local = inRange(k);
      if (local && isInner(k)) return;
      const Vec3 pk(q[0], q[1], q[2]);
      const Vec3 dm = pk - m;
      if (dm.squaredNorm() > reach2) return;
      const double along = dm.dot(u);
      if (along * along > r2) return;
      if ((pk - pa).squaredNorm() > four_r2 || (pk - pb).squaredNorm() > four_r2) return;
      // Triangle (b, a, k): the one that shares edge b -> a with the front edge's twin.
      const Vec3 kb = pk - pb;
      const Vec3 w = ba.cross(kb);
      const double w2 = w.squaredNorm();
      const double kbkb = kb.squaredNorm();
      if (!(w2 > 1e-12 * baba * kbkb)) return;
      const double wn = std::sqrt(w2);
      const double lim = cos_max * wn;
      if (!(w.dot(na) > lim) || !(w.dot(nb) > lim) || !(w.dot(N(k)) > lim)) return;
      const Vec3 cc = (baba * kb.cross(w) + kbkb * w.cross(ba)) / (2.0 * w2);
      double h2 = r2 - cc.squaredNorm();
      if (h2 < 0.0) {
        if (h2 < -1e-10 * r2) return;
        h2 = 0.0;
      }
      const Vec3 vk = pb + cc + (std::sqrt(h2) / wn) * w - m;
      const double c = v0.dot(vk) * inv_scale, sn = uxv0.dot(vk) * inv_scale;
      // Angles in (-1e-6, 0) count as 0: points on the starting sphere (co-circular ones).
      double angle;
      if (sn >= 0.0) angle = 1.0 - c;          // [0, 2]
      else if (sn > -1e-6 && c > 0.0) angle = sn;  // just below 0
      else angle = 3.0 + c;                    // (2, 4)
      if (angle < best) {
        best = angle;
        best_k = k;
      }
    };
    // The float tests, four points at a time where SSE2 is there (the same float operations
    // lane by lane as the scalar loop, so the same points pass), the rest in order.
    const SpatialGrid& grid = *p_->grid;
    const std::uint32_t* ids = grid.ids();
    const float *xs = grid.xs(), *ys = grid.ys(), *zs = grid.zs();
#ifdef __SSE2__
    const __m128 mx = _mm_set1_ps(mf[0]), my = _mm_set1_ps(mf[1]), mz = _mm_set1_ps(mf[2]);
    const __m128 ux = _mm_set1_ps(uf[0]), uy = _mm_set1_ps(uf[1]), uz = _mm_set1_ps(uf[2]);
    const __m128 reach2v = _mm_set1_ps(reach2f), r2v = _mm_set1_ps(r2f);
#endif
    grid.forEachRunInBox(m - half, m + half, [&](std::uint32_t s, std::uint32_t end) {
#ifdef __SSE2__
      for (; s + 4 <= end; s += 4) {
        const __m128 dx = _mm_sub_ps(_mm_loadu_ps(xs + s), mx);
        const __m128 dy = _mm_sub_ps(_mm_loadu_ps(ys + s), my);
        const __m128 dz = _mm_sub_ps(_mm_loadu_ps(zs + s), mz);
        const __m128 d2 = _mm_add_ps(_mm_add_ps(_mm_mul_ps(dx, dx), _mm_mul_ps(dy, dy)), _mm_mul_ps(dz, dz));
        const __m128 al = _mm_add_ps(_mm_add_ps(_mm_mul_ps(dx, ux), _mm_mul_ps(dy, uy)), _mm_mul_ps(dz, uz));
        const __m128 out = _mm_or_ps(_mm_cmpgt_ps(d2, reach2v), _mm_cmpgt_ps(_mm_mul_ps(al, al), r2v));
        unsigned keep = ~static_cast<unsigned>(_mm_movemask_ps(out)) & 0xfu;
        while (keep) {
          const unsigned j = static_cast<unsigned>(__builtin_ctz(keep));
          keep &= keep - 1;
          const float q[3] = {xs[s + j], ys[s + j], zs[s + j]};
          consider(ids[s + j], q);
        }
      }
#endif
      for (; s < end; ++s) {
        const float dx = xs[s] - mf[0], dy = ys[s] - mf[1], dz = zs[s] - mf[2];
        if (dx * dx + dy * dy + dz * dz > reach2f) continue;
        const float al = dx * uf[0] + dy * uf[1] + dz * uf[2];
        if (al * al > r2f) continue;
        const float q[3] = {xs[s], ys[s], zs[s]};
        consider(ids[s], q);
      }
    });
    return best_k;
  }

  // Bernardini's decision for the pivot of edge eid that touched k: freeze (k is another
  // slab's), boundary (nothing touched, k is inner, or the triangle would break the edge
  // manifold or its orientation), else add triangle (b, a, k), joining or gluing.
  void apply(std::uint32_t eid, std::uint32_t k) {
    const std::uint32_t a = edges[eid].a, b = edges[eid].b;
    if (k == kNone) {
      edges[eid].state = kBoundary;
      return;
    }
    if (!inRange(k)) {
      edges[eid].state = kFrozen;
      return;
    }
    if (isInner(k)) {
      edges[eid].state = kBoundary;
      return;
    }
    // New triangle (b, a, k) has half-edges b->a, a->k, k->b. An existing a-k edge must run
    // k -> a and be open (glue); likewise k-b must run b -> k.
    std::uint32_t e_ak = kNone, e_kb = kNone;
    if (p_->vfirst[k] != kNone) {
      e_ak = findEdge(a, k);
      e_kb = findEdge(k, b);
      if (e_ak != kNone && (edges[e_ak].state == kInner || edges[e_ak].a != k)) {
        edges[eid].state = kBoundary;
        return;
      }
      if (e_kb != kNone && (edges[e_kb].state == kInner || edges[e_kb].a != b)) {
        edges[eid].state = kBoundary;
        return;
      }
    }
    triangles.push_back({b, a, k});
    closeEdge(eid);
    if (e_ak != kNone) closeEdge(e_ak); else newEdge(a, k, b);
    if (e_kb != kNone) closeEdge(e_kb); else newEdge(k, b, a);
  }

  const Pass* p_;
  std::uint32_t lo_, hi_;
  std::vector<std::uint32_t> queue_;
  std::size_t head_ = 0;
  std::vector<std::pair<double, std::uint32_t>> nb_;
  const detail::Parallel* par_ = nullptr;
};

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

double spacingOf(const std::vector<float>& pos, const Bounds& bounds, std::size_t max_samples,
                 const detail::Parallel& par) {
  const std::size_t n = pos.size() / 3;
  if (n < 2) return 0.0;
  Vec3 ext = bounds.hi - bounds.lo;
  std::array<double, 3> e = {ext[0], ext[1], ext[2]};
  std::sort(e.begin(), e.end(), std::greater<double>());
  if (!(e[0] > 0.0)) return 0.0;
  const double area = e[0] * std::max(e[1], e[0] * 1e-3);
  const double cell = 2.0 * std::sqrt(area / double(n));
  SpatialGrid grid;
  grid.build(pos, cell, bounds.lo, bounds.hi, par);
  const std::size_t stride = std::max<std::size_t>(1, n / std::max<std::size_t>(1, max_samples));
  const std::size_t samples = (n + stride - 1) / stride;
  std::vector<double> nearest(samples, -1.0);
  par.forEach(static_cast<std::int64_t>(samples), 512, [&](std::int64_t s) {
    const std::size_t i = static_cast<std::size_t>(s) * stride;
    const Vec3 p = load(&pos[3 * i]);
    for (int ring = 1; ring <= 4; ++ring) {
      const double reach = ring * cell;
      double best = std::numeric_limits<double>::infinity();
      grid.forEachInBox(p - Vec3::Constant(reach), p + Vec3::Constant(reach), [&](std::uint32_t id, const float* q) {
        const double d2 = (load(q) - p).squaredNorm();
        if (d2 > 0.0 && d2 < best) best = d2;
      });
      if (best <= reach * reach) {
        nearest[s] = std::sqrt(best);
        break;
      }
    }
  });
  double sum = 0.0;
  std::size_t count = 0;
  for (double d : nearest)
    if (d >= 0.0) {
      sum += d;
      ++count;
    }
  return count ? sum / double(count) : 0.0;
}

}  // namespace

double meanPointSpacing(const Cloud& cloud, std::size_t max_samples) {
  const Points pts = collectPoints(cloud, false);
  return spacingOf(pts.pos, pts.bounds, max_samples, detail::Parallel(0));
}

void BallPivoting::reconstruct(geometry::TriangleMesh& mesh) {
  if (!cloud_) throw InputError("ball pivoting", "no input cloud was set");
  for (double r : radii_)
    if (!(r > 0.0) || !std::isfinite(r)) throw InputError("ball pivoting", "radius " + std::to_string(r) + " mm is not positive");
  for (double f : factors_)
    if (!(f > 0.0) || !std::isfinite(f)) throw InputError("ball pivoting", "radius factor " + std::to_string(f) + " is not positive");
  if (radii_.empty() && factors_.empty()) throw InputError("ball pivoting", "neither radii nor radius factors were given");
  const detail::Parallel par(threads_);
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
    stats_.mean_spacing = spacingOf(pts.pos, pts.bounds, 50000, par);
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

  // Internal order: sorted along the first radius's grid, so neighbours sit close in memory
  // and every slab is a contiguous index range.
  std::vector<SpatialGrid> grids(1);
  grids[0].build(pts.pos, kCellPerRadius * radii[0], pts.bounds.lo, pts.bounds.hi, par);
  {
    const auto& order = grids[0].order();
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
    grids[0].setIdentityOrder();
  }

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

  // Slabs: whole grid columns along the major axis, n/8 points each (16k to 40k: enough slabs
  // to balance two or more threads, few enough seams), but at least 8
  // columns (16 radii) wide. Their number depends on the data only.
  std::vector<std::uint32_t> slab_start{0};
  {
    const auto& cols = grids[0].columnStarts();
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
  }
  const std::size_t slabs = slab_start.size() - 1;
  stats_.slabs = slabs;

  stats_.seconds_setup = since(t_phase);
  t_phase = Clock::now();
  std::vector<Front> fronts;
  fronts.reserve(slabs);
  for (std::size_t s = 0; s < slabs; ++s) {
    fronts.emplace_back(&pass, slab_start[s], slab_start[s + 1]);
    // A surface mesh has about 2 triangles and 3 edges per vertex.
    const std::size_t pts_in_slab = slab_start[s + 1] - slab_start[s];
    fronts.back().edges.reserve(3 * pts_in_slab + pts_in_slab / 8 + 16);
    fronts.back().triangles.reserve(2 * pts_in_slab + pts_in_slab / 8 + 16);
  }
  par.forEach(static_cast<std::int64_t>(slabs), 1, [&](std::int64_t s) { fronts[s].seedAndGrow(); });

  // Stitch: concatenate the slabs' edges and triangles (offsetting their ids) into one front
  // over the whole cloud, and re-pivot the frozen edges.
  stats_.seconds_slabs = since(t_phase);
  t_phase = Clock::now();
  Front global(&pass, 0, static_cast<std::uint32_t>(n));
  global.setParallel(&par);
  {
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
  stats_.triangles_per_radius.push_back(global.triangles.size());
  stats_.seconds_stitch = since(t_phase);
  t_phase = Clock::now();

  // Larger radii: every open edge pivots again, then unused points may seed.
  for (std::size_t ri = 1; ri < radii.size(); ++ri) {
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
    stats_.triangles_per_radius.push_back(global.triangles.size() - before);
  }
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
