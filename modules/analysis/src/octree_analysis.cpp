#include "dingdent/analysis/octree_analysis.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <ctime>
#include <cmath>
#include <cstring>
#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>

#include "dingdent/common/error.h"
#include "dingdent/common/log.h"
#include "parallel.h"
#include "radix_sort.h"

namespace dingdent::analysis {

namespace {

constexpr const char* kWhere = "analysis.octree";

// One element's w * n, n its unit normal (zero: no normal). For area weights w = |w n| (half
// the cross product's length), for uniform weights w = 1.
struct WeightedNormal {
  float x, y, z;
};

// A node's running sums: W, sum w n, C = sum w |n|^2, and its element count. Keeping C (instead
// of assuming |n| = 1) makes sigma^2 = C/W - |B/W|^2 an identity for the stored normals: with
// area weights w = |w n| in double, C = W exactly; with uniform weights C = sum |n|^2.
struct Sums {
  double w = 0, bx = 0, by = 0, bz = 0, c = 0;
  std::uint32_t count = 0;
  void add(const WeightedNormal& e, bool area) {
    const double d2 = double(e.x) * e.x + double(e.y) * e.y + double(e.z) * e.z;
    if (!(d2 > 0.0)) return;
    const double we = area ? std::sqrt(d2) : 1.0;
    w += we;
    bx += e.x;
    by += e.y;
    bz += e.z;
    c += area ? we : d2;
    ++count;
  }
  void add(const Sums& o) {
    w += o.w;
    bx += o.bx;
    by += o.by;
    bz += o.bz;
    c += o.c;
    count += o.count;
  }
};

// One computed level while the reduction runs.
struct LevelWork {
  int level = 0;
  std::vector<std::uint64_t> keys;
  std::vector<Sums> sums;
  std::vector<std::uint32_t> child_begin;  // into the next finer computed level; size n + 1
  std::vector<std::uint32_t> elem_begin;   // into the sorted elements; size n + 1
  std::vector<float> sigma;
  std::vector<float> s;

  std::size_t bytes() const {
    return keys.capacity() * sizeof(std::uint64_t) + sums.capacity() * sizeof(Sums) +
           (child_begin.capacity() + elem_begin.capacity()) * sizeof(std::uint32_t) +
           (sigma.capacity() + s.capacity()) * sizeof(float);
  }
};

// Run starts of a non-decreasing group sequence g(0..n-1): starts[r] is the first index of
// run r, starts.back() == n. Two passes (count, write) over fixed chunks.
template <class GroupOf>
void runStarts(std::size_t n, const GroupOf& g, const detail::Parallel& par, std::vector<std::uint32_t>& starts) {
  starts.clear();
  if (n == 0) {
    starts.push_back(0);
    return;
  }
  const std::size_t chunks = std::clamp<std::size_t>(n / 32768, 1, 64);
  auto chunkBegin = [&](std::size_t c) { return n * c / chunks; };
  std::vector<std::size_t> counts(chunks + 1, 0);
  par.forEach(chunks, 1, [&](std::size_t c_index) {
    const std::ptrdiff_t c = static_cast<std::ptrdiff_t>(c_index);
    std::size_t k = 0;
    for (std::size_t i = chunkBegin(static_cast<std::size_t>(c)), e = chunkBegin(static_cast<std::size_t>(c) + 1); i < e; ++i)
      if (i == 0 || g(i) != g(i - 1)) ++k;
    counts[static_cast<std::size_t>(c) + 1] = k;
  });
  for (std::size_t c = 0; c < chunks; ++c) counts[c + 1] += counts[c];
  starts.resize(counts[chunks] + 1);
  starts.back() = static_cast<std::uint32_t>(n);
  par.forEach(chunks, 1, [&](std::size_t c_index) {
    const std::ptrdiff_t c = static_cast<std::ptrdiff_t>(c_index);
    std::size_t w = counts[static_cast<std::size_t>(c)];
    for (std::size_t i = chunkBegin(static_cast<std::size_t>(c)), e = chunkBegin(static_cast<std::size_t>(c) + 1); i < e; ++i)
      if (i == 0 || g(i) != g(i - 1)) starts[w++] = static_cast<std::uint32_t>(i);
  });
}

void computeSigma(LevelWork& lw, const detail::Parallel& par) {
  const std::size_t n = lw.keys.size();
  lw.sigma.assign(n, 0.0f);
  par.forEach(n, 2048, [&](std::size_t j_index) {
    const std::ptrdiff_t j = static_cast<std::ptrdiff_t>(j_index);
    const Sums& a = lw.sums[static_cast<std::size_t>(j)];
    if (!(a.w > 0.0)) return;
    const double mx = a.bx / a.w, my = a.by / a.w, mz = a.bz / a.w;
    const double var = a.c / a.w - (mx * mx + my * my + mz * mz);
    lw.sigma[static_cast<std::size_t>(j)] = static_cast<float>(std::sqrt(std::max(var, 0.0)));
  });
}

// Fixed-size chunks for reductions whose result must not depend on the thread count.
constexpr std::size_t kChunks = 64;

}  // namespace

const char* variantName(Variant v) {
  switch (v) {
    case Variant::TriangleArea: return "triangle_area";
    case Variant::TriangleUniform: return "triangle_uniform";
    case Variant::PointUniform: return "point_uniform";
  }
  return "?";
}
const char* metricName(Metric m) { return m == Metric::S ? "s" : "sigma"; }
const char* thresholdModeName(ThresholdMode m) {
  switch (m) {
    case ThresholdMode::Value: return "value";
    case ThresholdMode::Bin: return "bin";
    case ThresholdMode::Percentile: return "percentile";
    case ThresholdMode::Auto: return "auto";
  }
  return "?";
}
Variant parseVariant(const std::string& name) {
  for (Variant v : {Variant::TriangleArea, Variant::TriangleUniform, Variant::PointUniform})
    if (name == variantName(v)) return v;
  throw std::invalid_argument("unknown variant '" + name + "' (triangle_area, triangle_uniform, point_uniform)");
}
Metric parseMetric(const std::string& name) {
  if (name == "s") return Metric::S;
  if (name == "sigma") return Metric::Sigma;
  throw std::invalid_argument("unknown metric '" + name + "' (s, sigma)");
}
ThresholdMode parseThresholdMode(const std::string& name) {
  for (ThresholdMode m : {ThresholdMode::Value, ThresholdMode::Bin, ThresholdMode::Percentile, ThresholdMode::Auto})
    if (name == thresholdModeName(m)) return m;
  throw std::invalid_argument("unknown threshold mode '" + name + "' (value, bin, percentile, auto)");
}

long OctreeLevel::find(std::uint64_t key) const {
  auto it = std::lower_bound(nodes.begin(), nodes.end(), key,
                             [](const OctreeNode& n, std::uint64_t k) { return n.key < k; });
  if (it == nodes.end() || it->key != key) return -1;
  return static_cast<long>(it - nodes.begin());
}

const OctreeLevel* OctreeAnalysisResult::level(int k) const {
  for (const auto& l : levels)
    if (l.level == k) return &l;
  return nullptr;
}

namespace {
// Cell index along one axis at a level with `cells` = 2^k cells: floor((coord - origin) * scale)
// with scale = 2^k / root, clamped. scale differs between levels by exact powers of two, so a
// cell's index at level k is its index at any finer level shifted right.
inline std::uint32_t cellIndex(double coord, double origin, double scale, double max_index) {
  const double u = (coord - origin) * scale;
  // For u >= 0 truncation is floor (and needs no libm call on the generic x86-64 target).
  if (!(u > 0.0)) return 0;
  return static_cast<std::uint32_t>(u >= max_index ? max_index : u);
}
// Morton encoding by table: the spread bits of every byte value, three lookups per axis.
struct SpreadTable {
  std::uint32_t t[256];
  constexpr SpreadTable() : t() {
    for (std::uint32_t v = 0; v < 256; ++v) t[v] = static_cast<std::uint32_t>(mortonSpread(v));
  }
};
constexpr SpreadTable kSpread{};
inline std::uint64_t spreadByTable(std::uint32_t v) {
  return std::uint64_t{kSpread.t[v & 255u]} | (std::uint64_t{kSpread.t[(v >> 8) & 255u]} << 24) |
         (std::uint64_t{kSpread.t[(v >> 16) & 31u]} << 48);
}
inline std::uint64_t mortonByTable(std::uint32_t x, std::uint32_t y, std::uint32_t z) {
  return spreadByTable(x) | (spreadByTable(y) << 1) | (spreadByTable(z) << 2);
}
}  // namespace

std::uint64_t OctreeAnalysisResult::cellKey(const Eigen::Vector3f& p, int k) const {
  const double cells = static_cast<double>(1ull << k), scale = cells / root_size;
  return mortonEncode(cellIndex(p.x(), origin.x(), scale, cells - 1), cellIndex(p.y(), origin.y(), scale, cells - 1),
                      cellIndex(p.z(), origin.z(), scale, cells - 1));
}

int OctreeAnalysis::deriveLevel(double root_size, double min_size_mm, double fraction, double mean_edge_mm) {
  const double target = fraction * min_size_mm;
  int level = 1;
  if (target > 0.0 && root_size > 0.0) level = static_cast<int>(std::ceil(std::log2(root_size / target) - 1e-9));
  level = std::clamp(level, 1, 20);
  if (mean_edge_mm > 0.0)
    while (level > 1 && root_size / static_cast<double>(1ull << level) < 4.0 * mean_edge_mm) --level;
  return level;
}

void OctreeAnalysis::compute(OctreeAnalysisResult& result) {
  result = OctreeAnalysisResult{};
  if (!mesh_) throw InputError(kWhere, "no input mesh");
  const geometry::TriangleMesh& mesh = *mesh_;
  const std::size_t nv = mesh.vertices.size(), nt = mesh.triangles.size();
  if (nt == 0) throw InputError(kWhere, "the mesh has no triangles");
  if (nt >= std::numeric_limits<std::uint32_t>::max() || nv >= std::numeric_limits<std::uint32_t>::max())
    throw InputError(kWhere, "the mesh has more than 2^32 triangles or vertices");
  if (!(cell_fraction_ > 0.0)) throw InputError(kWhere, "cell fraction must be > 0");
  const detail::Parallel par(threads_);
  const std::string method = auto_method_.empty() ? std::string(kDefaultAutoMethod) : auto_method_;
  if (threshold_mode_ == ThresholdMode::Auto) {
    const auto names = autoThresholdMethods();
    if (std::find(names.begin(), names.end(), method) == names.end())
      throw InputError(kWhere, "unknown automatic threshold method '" + method + "'");
  }
  if (threshold_mode_ == ThresholdMode::Bin && (threshold_bin_ < 1 || threshold_bin_ > kHistogramBins + 1))
    throw InputError(kWhere, "threshold bin must be in 1..257");

  auto clock_last = std::chrono::steady_clock::now();
  auto threadCpu = [] {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
  };
  double cpu_last = threadCpu();
  auto phase = [&](const char* name) {
    const auto now = std::chrono::steady_clock::now();
    const double cpu = threadCpu();
    result.phase_seconds.emplace_back(name, std::chrono::duration<double>(now - clock_last).count());
    result.phase_cpu_seconds.emplace_back(name, cpu - cpu_last);
    clock_last = now;
    cpu_last = cpu;
  };
  // --- Pass 1: validation, bounding box, total area (fixed chunks: thread-count independent).
  std::vector<std::array<double, 8>> part(kChunks);  // min xyz, max xyz, sampled area, samples
  const std::size_t area_stride = std::max<std::size_t>(1, nt / 65536);
  std::vector<int> bad(kChunks, 0);
  par.forEach(kChunks, 1, [&](std::size_t c_index) {
    const std::ptrdiff_t c = static_cast<std::ptrdiff_t>(c_index);
    auto& p = part[static_cast<std::size_t>(c)];
    const double inf = std::numeric_limits<double>::infinity();
    p = {inf, inf, inf, -inf, -inf, -inf, 0.0, 0.0};
    const std::size_t vb = nv * c / kChunks, ve = nv * (c + 1) / kChunks;
    for (std::size_t i = vb; i < ve; ++i) {
      const Eigen::Vector3f& v = mesh.vertices[i];
      if (!v.allFinite()) bad[static_cast<std::size_t>(c)] |= 1;
      for (int a = 0; a < 3; ++a) {
        p[a] = std::min(p[a], double(v[a]));
        p[3 + a] = std::max(p[3 + a], double(v[a]));
      }
    }
    // The mean triangle area (for the derived level) from every area_stride-th triangle.
    // (Every triangle's indices are checked where the triangles are read in full, below.)
    const std::size_t tb = nt * c / kChunks, te = nt * (c + 1) / kChunks;
    for (std::size_t t = (tb + area_stride - 1) / area_stride * area_stride; t < te; t += area_stride) {
      const Eigen::Vector3i& f = mesh.triangles[t];
      if (f.minCoeff() < 0 || static_cast<std::size_t>(f.maxCoeff()) >= nv) {
        bad[static_cast<std::size_t>(c)] |= 2;
        break;
      }
      p[6] += 0.5 * double(mesh.faceNormalScaled(t).norm());
      p[7] += 1.0;
    }
  });
  std::array<double, 8> box = part[0];
  int badness = 0;
  for (std::size_t c = 0; c < kChunks; ++c) {
    for (int a = 0; a < 3; ++a) {
      box[a] = std::min(box[a], part[c][a]);
      box[3 + a] = std::max(box[3 + a], part[c][3 + a]);
    }
    if (c > 0) {
      box[6] += part[c][6];
      box[7] += part[c][7];
    }
    badness |= bad[c];
  }
  if (badness & 1) throw InputError(kWhere, "the mesh has non-finite vertex coordinates");
  if (badness & 2) throw InputError(kWhere, "a triangle refers to a vertex that does not exist");

  double root = std::max({box[3] - box[0], box[4] - box[1], box[5] - box[2]});
  if (!(root > 0.0)) root = 1.0;
  result.root_size = root;
  result.origin = Eigen::Vector3d(0.5 * (box[0] + box[3]) - 0.5 * root, 0.5 * (box[1] + box[4]) - 0.5 * root,
                                  0.5 * (box[2] + box[5]) - 0.5 * root);
  result.variant = variant_;
  result.metric = metric_;

  phase("pass1");
  // --- Levels.
  int L = analysis_level_;
  if (L < 0) {
    if (!(min_size_ > 0.0)) throw InputError(kWhere, "the minimum deformation size must be > 0");
    const double mean_edge = box[7] > 0 ? std::sqrt(2.0 * box[6] / box[7]) : 0.0;
    L = deriveLevel(root, min_size_, cell_fraction_, mean_edge);
    result.level_derived = true;
  }
  if (L > kMaxMortonLevel - 1) throw InputError(kWhere, "analysis level must be <= 20");
  std::set<int> analysis_levels{L};
  for (int k : extra_levels_) {
    if (k < 0 || k > kMaxMortonLevel - 1) throw InputError(kWhere, "levels must be in 0..20");
    analysis_levels.insert(k);
  }
  std::set<int> computed;
  for (int k : analysis_levels) {
    if (k > 0) computed.insert(k - 1);
    computed.insert(k);
    computed.insert(k + 1);
  }
  const int F = *computed.rbegin();
  result.analysis_level = L;

  // --- Elements: w n and the Morton key at level F.
  const bool points = variant_ == Variant::PointUniform;
  const std::size_t ne = points ? nv : nt;
  std::size_t peak = 0;
  std::vector<Eigen::Vector3f> vertex_normals;
  if (points) {
    // Area-weighted average of the incident face normals; serial, so the sums are the same
    // for every thread count.
    vertex_normals.assign(nv, Eigen::Vector3f::Zero());
    for (std::size_t t = 0; t < nt; ++t) {
      const Eigen::Vector3i& f = mesh.triangles[t];
      if (f.minCoeff() < 0 || static_cast<std::size_t>(f.maxCoeff()) >= nv)
        throw InputError(kWhere, "a triangle refers to a vertex that does not exist");
      const Eigen::Vector3f n = mesh.faceNormalScaled(t);
      for (int a = 0; a < 3; ++a) vertex_normals[static_cast<std::size_t>(f[a])] += n;
    }
  }
  int idx_bits = 1;
  while ((std::uint64_t{1} << idx_bits) < ne) ++idx_bits;
  const bool packed = 3 * F + idx_bits <= 64;
  detail::Buffer<std::uint64_t> keys(ne), scratch;
  detail::Buffer<std::uint32_t> ids;  // only when keys and ids do not fit one word
  if (!packed) ids.resize(ne);
  const double ox = result.origin.x(), oy = result.origin.y(), oz = result.origin.z();
  const double max_index = static_cast<double>((1ull << F) - 1), scale = (max_index + 1.0) / root;
  const bool area = variant_ == Variant::TriangleArea;
  detail::Buffer<WeightedNormal> wn(ne);
  std::atomic<bool> bad_index{false};
  // The hot loop, on raw pointers and one element kind at a time.
  const Eigen::Vector3f* const V = mesh.vertices.data();
  const Eigen::Vector3i* const T = mesh.triangles.data();
  const Eigen::Vector3f* const VN = vertex_normals.data();
  std::uint64_t* const K = keys.data();
  std::uint32_t* const I = ids.data();
  WeightedNormal* const WN = wn.data();
  const int nv_int = static_cast<int>(nv);
  par.forRange(ne, 4096, [&](std::size_t b, std::size_t e) {
    bool bad = false;
    for (std::size_t i = b; i < e; ++i) {
      Eigen::Vector3f p, n;
      if (points) {
        p = V[i];
        n = VN[i];
      } else {
        const Eigen::Vector3i f = T[i];
        if ((f[0] | f[1] | f[2]) < 0 || f[0] >= nv_int || f[1] >= nv_int || f[2] >= nv_int) {
          bad = true;
          K[i] = 0;
          WN[i] = {0.0f, 0.0f, 0.0f};
          continue;
        }
        const Eigen::Vector3f v0 = V[f[0]], v1 = V[f[1]], v2 = V[f[2]];
        p = (v0 + v1 + v2) / 3.0f;     // as TriangleMesh::centroid
        n = (v1 - v0).cross(v2 - v0);  // as TriangleMesh::faceNormalScaled
      }
      const float sq = n.squaredNorm();
      WeightedNormal w{0.0f, 0.0f, 0.0f};
      if (sq > 0.0f && sq <= std::numeric_limits<float>::max()) {
        if (area) {
          w = {0.5f * n.x(), 0.5f * n.y(), 0.5f * n.z()};
        } else {
          const Eigen::Vector3f u = n / std::sqrt(sq);
          w = {u.x(), u.y(), u.z()};
        }
      }
      WN[i] = w;
      const std::uint64_t key = mortonByTable(cellIndex(p.x(), ox, scale, max_index), cellIndex(p.y(), oy, scale, max_index),
                                              cellIndex(p.z(), oz, scale, max_index));
      if (packed) {
        K[i] = (key << idx_bits) | i;
      } else {
        K[i] = key;
        I[i] = static_cast<std::uint32_t>(i);
      }
    }
    if (bad) bad_index.store(true, std::memory_order_relaxed);
  });
  if (bad_index.load()) throw InputError(kWhere, "a triangle refers to a vertex that does not exist");
  vertex_normals.clear();
  vertex_normals.shrink_to_fit();

  phase("elements");
  // --- Sort by key (stable: equal keys keep element order).
  if (packed) {
    detail::radixSortBits(keys, scratch, idx_bits, idx_bits + 3 * F, par);
  } else {
    std::vector<std::pair<std::uint64_t, std::uint32_t>> pairs(ne);
    for (std::size_t i = 0; i < ne; ++i) pairs[i] = {keys[i], ids[i]};
    std::sort(pairs.begin(), pairs.end());
    for (std::size_t i = 0; i < ne; ++i) {
      keys[i] = pairs[i].first;
      ids[i] = pairs[i].second;
    }
    scratch.resize(ne * 2);  // for the memory figure: the pairs' size
  }
  const std::uint64_t id_mask = (std::uint64_t{1} << std::min(idx_bits, 63)) - 1;
  auto keyAt = [&](std::size_t i) { return packed ? keys[i] >> idx_bits : keys[i]; };
  auto idAt = [&](std::size_t i) -> std::size_t { return packed ? keys[i] & id_mask : ids[i]; };
  auto buffersBytes = [&]() {
    return keys.capacity() * sizeof(std::uint64_t) + scratch.capacity() * sizeof(std::uint64_t) +
           ids.capacity() * sizeof(std::uint32_t) + vertex_normals.capacity() * sizeof(Eigen::Vector3f) +
           wn.capacity() * sizeof(WeightedNormal);
  };
  peak = std::max(peak, buffersBytes());
  scratch.clear();
  scratch.shrink_to_fit();

  phase("sort");
  // --- Finest level from the sorted elements, then each coarser computed level from the
  // next finer one.
  std::vector<LevelWork> work(computed.size());  // ascending level
  {
    std::size_t w = 0;
    for (int k : computed) work[w++].level = k;
  }
  {
    // One pass over the sorted elements: fixed chunks, each moved forward to a run start so
    // that no run straddles two chunks; each chunk collects its runs (one buffer per chunk,
    // not per node), then the chunks are concatenated in order.
    LevelWork& lw = work.back();
    const std::size_t chunks = std::clamp<std::size_t>(ne / 65536, 1, 64);
    std::vector<std::size_t> bound(chunks + 1);
    for (std::size_t c = 0; c <= chunks; ++c) {
      std::size_t b = ne * c / chunks;
      while (b > 0 && b < ne && keyAt(b) == keyAt(b - 1)) ++b;
      bound[c] = b;
    }
    struct ChunkRuns {
      std::vector<std::uint64_t> keys;
      std::vector<Sums> sums;
      std::vector<std::uint32_t> starts;
    };
    std::vector<ChunkRuns> parts(chunks);
    par.forEach(chunks, 1, [&](std::size_t c) {
      ChunkRuns& out = parts[c];
      const std::size_t b = std::max(bound[c], c > 0 ? bound[c - 1] : std::size_t{0}), e = std::max(bound[c + 1], b);
      std::uint64_t current = 0;
      for (std::size_t i = b; i < e; ++i) {
        const std::uint64_t k = keyAt(i);
        if (i == b || k != current) {
          current = k;
          out.keys.push_back(k);
          out.sums.emplace_back();
          out.starts.push_back(static_cast<std::uint32_t>(i));
        }
        out.sums.back().add(wn[idAt(i)], area);
      }
    });
    std::size_t n = 0;
    for (const auto& part : parts) n += part.keys.size();
    lw.keys.resize(n);
    lw.sums.resize(n);
    lw.elem_begin.resize(n + 1);
    lw.elem_begin[n] = static_cast<std::uint32_t>(ne);
    std::size_t at = 0;
    std::size_t part_bytes = 0;
    for (auto& part : parts) {
      std::copy(part.keys.begin(), part.keys.end(), lw.keys.begin() + static_cast<std::ptrdiff_t>(at));
      std::copy(part.sums.begin(), part.sums.end(), lw.sums.begin() + static_cast<std::ptrdiff_t>(at));
      std::copy(part.starts.begin(), part.starts.end(), lw.elem_begin.begin() + static_cast<std::ptrdiff_t>(at));
      at += part.keys.size();
      part_bytes += part.keys.capacity() * sizeof(std::uint64_t) + part.sums.capacity() * sizeof(Sums) +
                    part.starts.capacity() * sizeof(std::uint32_t);
    }
    peak = std::max(peak, buffersBytes() + work.back().bytes() + part_bytes);
  }
  peak = std::max(peak, buffersBytes() + work.back().bytes());
  vertex_normals.clear();
  vertex_normals.shrink_to_fit();
  for (std::size_t w = work.size() - 1; w-- > 0;) {
    LevelWork& lw = work[w];
    const LevelWork& fine = work[w + 1];
    const int shift = 3 * (fine.level - lw.level);
    runStarts(fine.keys.size(), [&](std::size_t j) { return fine.keys[j] >> shift; }, par, lw.child_begin);
    const std::size_t n = lw.child_begin.size() - 1;
    lw.keys.resize(n);
    lw.sums.assign(n, Sums{});
    lw.elem_begin.resize(n + 1);
    lw.elem_begin[n] = static_cast<std::uint32_t>(ne);
    par.forEach(n, 2048, [&](std::size_t r_index) {
      const std::ptrdiff_t r = static_cast<std::ptrdiff_t>(r_index);
      const std::size_t b = lw.child_begin[static_cast<std::size_t>(r)], e = lw.child_begin[static_cast<std::size_t>(r) + 1];
      Sums a;
      for (std::size_t j = b; j < e; ++j) a.add(fine.sums[j]);
      lw.sums[static_cast<std::size_t>(r)] = a;
      lw.keys[static_cast<std::size_t>(r)] = fine.keys[b] >> shift;
      lw.elem_begin[static_cast<std::size_t>(r)] = fine.elem_begin[b];
    });
  }
  for (LevelWork& lw : work) computeSigma(lw, par);

  phase("reduce");
  // --- s (eq. 7) at the analysis levels.
  for (std::size_t w = 0; w < work.size(); ++w) {
    LevelWork& lw = work[w];
    if (!analysis_levels.count(lw.level)) continue;
    const LevelWork& fine = work[w + 1];  // level + 1, always computed
    const LevelWork* coarse = lw.level > 0 ? &work[w - 1] : nullptr;  // level - 1
    const std::size_t n = lw.keys.size();
    lw.s.assign(n, 0.0f);
    std::vector<float> parent_sigma;
    if (coarse) {
      parent_sigma.resize(n);
      const std::size_t np = coarse->keys.size();
      par.forEach(np, 2048, [&](std::size_t p) {
        for (std::size_t j = coarse->child_begin[p]; j < coarse->child_begin[p + 1]; ++j) parent_sigma[j] = coarse->sigma[p];
      });
    }
    par.forEach(n, 2048, [&](std::size_t jj_index) {
      const std::ptrdiff_t jj = static_cast<std::ptrdiff_t>(jj_index);
      const std::size_t j = static_cast<std::size_t>(jj);
      double child_sum = 0.0;
      int children = 0;
      for (std::size_t c = lw.child_begin[j]; c < lw.child_begin[j + 1]; ++c)
        if (fine.sums[c].w > 0.0) {
          child_sum += fine.sigma[c];
          ++children;
        }
      const double child_mean = children ? child_sum / children : 0.0;
      const double s = coarse ? (double(parent_sigma[j]) + lw.sigma[j] + child_mean) / 3.0
                              : (double(lw.sigma[j]) + child_mean) / 2.0;
      lw.s[j] = static_cast<float>(s);
    });
  }

  phase("s");
  // --- Output nodes.
  result.levels.resize(work.size());
  for (std::size_t w = 0; w < work.size(); ++w) {
    const LevelWork& lw = work[w];
    OctreeLevel& out = result.levels[w];
    out.level = lw.level;
    out.cell_size = result.cellSize(lw.level);
    out.has_s = !lw.s.empty();
    const std::size_t n = lw.keys.size();
    out.nodes.resize(n);
    par.forEach(n, 2048, [&](std::size_t jj_index) {
      const std::ptrdiff_t jj = static_cast<std::ptrdiff_t>(jj_index);
      const std::size_t j = static_cast<std::size_t>(jj);
      const Sums& a = lw.sums[j];
      OctreeNode& node = out.nodes[j];
      node.key = lw.keys[j];
      node.count = a.count;
      node.weight = static_cast<float>(a.w);
      node.mean_normal = a.w > 0.0 ? Eigen::Vector3f(float(a.bx / a.w), float(a.by / a.w), float(a.bz / a.w))
                                   : Eigen::Vector3f::Zero();
      node.sigma = lw.sigma[j];
      node.s = out.has_s ? lw.s[j] : std::numeric_limits<float>::quiet_NaN();
    });
  }

  phase("nodes");
  // --- Histogram and threshold at level L.
  std::size_t wl = 0;
  while (work[wl].level != L) ++wl;
  const LevelWork& lw = work[wl];
  const std::vector<float>& metric = metric_ == Metric::S ? lw.s : lw.sigma;
  std::vector<double> values;
  values.reserve(lw.keys.size());
  for (std::size_t j = 0; j < lw.keys.size(); ++j)
    if (lw.sums[j].w > 0.0) values.push_back(metric[j]);
  result.histogram = Histogram::of(values);
  const Histogram& h = result.histogram;
  ChosenThreshold& th = result.threshold;
  th.mode = threshold_mode_;
  switch (threshold_mode_) {
    case ThresholdMode::Value:
      th.method = "value";
      th.value = threshold_value_;
      th.bin = th.value > h.max ? kHistogramBins + 1 : h.binOf(th.value);
      break;
    case ThresholdMode::Bin: th.method = "bin"; th.bin = threshold_bin_; break;
    case ThresholdMode::Percentile:
      th.method = "percentile";
      th.bin = percentileBin(h, threshold_percentile_);
      break;
    case ThresholdMode::Auto:
      th.method = method;
      th.bin = autoThresholdBin(h, method);
      break;
  }
  if (threshold_mode_ != ThresholdMode::Value) th.value = h.lowerEdge(th.bin);
  for (std::size_t j = 0; j < lw.keys.size(); ++j) {
    if (!(lw.sums[j].w > 0.0)) continue;
    const bool feature = threshold_mode_ == ThresholdMode::Value ? double(metric[j]) >= th.value
                                                                 : h.binOf(metric[j]) >= th.bin;
    if (feature) result.feature_nodes.push_back(static_cast<std::uint32_t>(j));
  }

  phase("threshold");
  // --- Per-triangle and per-vertex s (level L).
  result.triangle_s.assign(nt, 0.0f);
  result.vertex_s.assign(nv, 0.0f);
  std::vector<float>& own = points ? result.vertex_s : result.triangle_s;
  const std::size_t n_l = lw.keys.size();
  par.forEach(n_l, 2048, [&](std::size_t jj_index) {
    const std::ptrdiff_t jj = static_cast<std::ptrdiff_t>(jj_index);
    const std::size_t j = static_cast<std::size_t>(jj);
    for (std::size_t i = lw.elem_begin[j]; i < lw.elem_begin[j + 1]; ++i) own[idAt(i)] = lw.s[j];
  });
  std::size_t derived_bytes = 0;
  if (points) {
    par.forEach(nt, 2048, [&](std::size_t t_index) {
      const std::ptrdiff_t t = static_cast<std::ptrdiff_t>(t_index);
      const Eigen::Vector3i& f = mesh.triangles[static_cast<std::size_t>(t)];
      result.triangle_s[static_cast<std::size_t>(t)] =
          (result.vertex_s[static_cast<std::size_t>(f[0])] + result.vertex_s[static_cast<std::size_t>(f[1])] +
           result.vertex_s[static_cast<std::size_t>(f[2])]) / 3.0f;
    });
  } else {
    // The highest s of the incident triangles. s >= 0, so comparing the floats' bit patterns
    // as unsigned integers orders them like the floats: an atomic max on those bits gives the
    // same result in any order, with no extra buffer.
    static_assert(sizeof(float) == sizeof(std::uint32_t), "float is 32 bits");
    auto* bits = reinterpret_cast<std::uint32_t*>(result.vertex_s.data());
    const bool serial = par.threads() == 1;  // plain stores: no locked instructions
    par.forRange(nt, 8192, [&](std::size_t tb, std::size_t te) {
      for (std::size_t t = tb; t < te; ++t) {
        const Eigen::Vector3i& f = mesh.triangles[t];
        std::uint32_t sb;
        std::memcpy(&sb, &result.triangle_s[t], sizeof sb);
        for (int k = 0; k < 3; ++k) {
          std::uint32_t* slot = bits + f[k];
          if (serial) {
            if (sb > *slot) *slot = sb;
          } else {
            std::uint32_t cur = __atomic_load_n(slot, __ATOMIC_RELAXED);
            while (sb > cur && !__atomic_compare_exchange_n(slot, &cur, sb, true, __ATOMIC_RELAXED, __ATOMIC_RELAXED)) {
            }
          }
        }
      }
    });
  }

  std::size_t result_bytes = (result.triangle_s.capacity() + result.vertex_s.capacity()) * sizeof(float) +
                             result.feature_nodes.capacity() * sizeof(std::uint32_t);
  for (const auto& l : result.levels) result_bytes += l.nodes.capacity() * sizeof(OctreeNode);
  std::size_t work_bytes = 0;
  for (const auto& l : work) work_bytes += l.bytes();
  peak = std::max(peak, buffersBytes() + work_bytes + result_bytes + derived_bytes);
  result.peak_bytes = peak;
  phase("display");

  std::ostringstream msg;
  msg << kWhere << ": " << variantName(variant_) << ", level " << L << (result.level_derived ? " (derived)" : "")
      << ", cell " << result.cellSize(L) << " mm, " << lw.keys.size() << " nodes, " << result.feature_nodes.size()
      << " feature nodes (" << metricName(metric_) << " >= " << th.value << ", " << th.method << ")";
  log::detail(msg.str());
}

}  // namespace dingdent::analysis
