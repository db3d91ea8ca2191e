#pragma once
// Ball pivoting's working types (Bernardini et al. 1999): the r-ball's centre, one radius
// pass's shared data, the edges and the growing Front. Included by ball_pivoting.cpp only:
// everything stays in one translation unit with internal linkage, as before the split, so
// the compiler sees the hot loops exactly as it did.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#ifdef __SSE2__
#include <emmintrin.h>
#endif

#include <Eigen/Core>

#include "dingdent/common/parallel.h"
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
  void setParallel(const ParallelLoops* par) { par_ = par; }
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
  void seedAndGrowParallel(const ParallelLoops& par) {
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
  void growParallel(const ParallelLoops& par) {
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
  const ParallelLoops* par_ = nullptr;
};

}  // namespace
}  // namespace dingdent::surface
