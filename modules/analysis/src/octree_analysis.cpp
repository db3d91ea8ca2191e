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
#include "dingdent/geometry/mesh_topology.h"
#include "octree_work.h"
#include "radix_sort.h"

namespace dingdent::analysis {

namespace {
constexpr const char* kWhere = "analysis.octree";
}  // namespace

int OctreeAnalysis::deriveLevel(double root_size, double min_size_mm, double fraction, double mean_edge_mm) {
  const double target = fraction * min_size_mm;
  int level = 1;
  if (target > 0.0 && root_size > 0.0) level = static_cast<int>(std::ceil(std::log2(root_size / target) - 1e-9));
  level = std::clamp(level, 1, 20);
  if (mean_edge_mm > 0.0)
    while (level > 1 && root_size / static_cast<double>(1ull << level) < 4.0 * mean_edge_mm) --level;
  return level;
}


namespace detail {

// One run of OctreeAnalysis::compute: the settings and the buffers shared by its phases, one
// member function a phase, in the order compute() calls them.
class OctreeRun {
public:
  OctreeRun(const OctreeAnalysis& a, OctreeAnalysisResult& result)
      : a_(a), mesh_(*a.mesh_), nv_(mesh_.vertices.size()), nt_(mesh_.triangles.size()), par_(a.threads_),
        result_(result) {}

  void phase(const char* name);
  void boundsAndArea();
  void chooseLevels();
  void elements();
  void sortElements();
  void finestLevel();
  void coarserLevels();
  void sValues();
  void outputNodes();
  void threshold();
  void displayValues();
  void logSummary() const;

private:
  static double threadCpu() {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
  }
  std::uint64_t keyAt(std::size_t i) const { return packed_ ? keys_[i] >> idx_bits_ : keys_[i]; }
  std::size_t idAt(std::size_t i) const { return packed_ ? keys_[i] & id_mask_ : ids_[i]; }
  std::size_t buffersBytes() const {
    return keys_.capacity() * sizeof(std::uint64_t) + scratch_.capacity() * sizeof(std::uint64_t) +
           ids_.capacity() * sizeof(std::uint32_t) + vertex_normals_.capacity() * sizeof(Eigen::Vector3f) +
           wn_.capacity() * sizeof(WeightedNormal);
  }
  const LevelWork& analysisLevelWork() const {
    std::size_t wl = 0;
    while (work_[wl].level != L_) ++wl;
    return work_[wl];
  }

  const OctreeAnalysis& a_;
  const geometry::TriangleMesh& mesh_;
  const std::size_t nv_, nt_;
  const ParallelLoops par_;
  OctreeAnalysisResult& result_;
  std::chrono::steady_clock::time_point clock_last_ = std::chrono::steady_clock::now();
  double cpu_last_ = threadCpu();

  std::array<double, 8> box_{};  // min xyz, max xyz, sampled area, samples
  int L_ = 0, F_ = 0;             // the analysis level, the finest computed level
  std::set<int> analysis_levels_, computed_;
  bool points_ = false, area_ = false, packed_ = false;
  std::size_t ne_ = 0;  // elements: vertices or triangles
  int idx_bits_ = 1;
  std::uint64_t id_mask_ = 0;
  std::size_t peak_ = 0;
  std::vector<Eigen::Vector3f> vertex_normals_;
  Buffer<std::uint64_t> keys_, scratch_;
  Buffer<std::uint32_t> ids_;  // only when keys and ids do not fit one word
  Buffer<WeightedNormal> wn_;
  std::vector<LevelWork> work_;  // ascending level
};

void OctreeRun::phase(const char* name) {
  const auto now = std::chrono::steady_clock::now();
  const double cpu = threadCpu();
  result_.phase_seconds.emplace_back(name, std::chrono::duration<double>(now - clock_last_).count());
  result_.phase_cpu_seconds.emplace_back(name, cpu - cpu_last_);
  clock_last_ = now;
  cpu_last_ = cpu;
}

// Pass 1: validation, bounding box, total area (fixed chunks: thread-count independent).
void OctreeRun::boundsAndArea() {
  const geometry::TriangleMesh& mesh = mesh_;
  const std::size_t nv = nv_, nt = nt_;
  std::vector<std::array<double, 8>> part(kChunks);  // min xyz, max xyz, sampled area, samples
  const std::size_t area_stride = std::max<std::size_t>(1, nt / 65536);
  std::vector<int> bad(kChunks, 0);
  par_.forEach(kChunks, 1, [&](std::size_t c_index) {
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
  std::array<double, 8>& box = box_;
  box = part[0];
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
  result_.root_size = root;
  result_.origin = Eigen::Vector3d(0.5 * (box[0] + box[3]) - 0.5 * root, 0.5 * (box[1] + box[4]) - 0.5 * root,
                                   0.5 * (box[2] + box[5]) - 0.5 * root);
  result_.variant = a_.variant_;
  result_.metric = a_.metric_;
}

// The analysis level L (given or derived), the levels with s, and every level computed.
void OctreeRun::chooseLevels() {
  int L = a_.analysis_level_;
  if (L < 0) {
    if (!(a_.min_size_ > 0.0)) throw InputError(kWhere, "the minimum deformation size must be > 0");
    const double mean_edge = box_[7] > 0 ? std::sqrt(2.0 * box_[6] / box_[7]) : 0.0;
    L = OctreeAnalysis::deriveLevel(result_.root_size, a_.min_size_, a_.cell_fraction_, mean_edge);
    result_.level_derived = true;
  }
  if (L > kMaxMortonLevel - 1) throw InputError(kWhere, "analysis level must be <= 20");
  analysis_levels_ = {L};
  for (int k : a_.extra_levels_) {
    if (k < 0 || k > kMaxMortonLevel - 1) throw InputError(kWhere, "levels must be in 0..20");
    analysis_levels_.insert(k);
  }
  for (int k : analysis_levels_) {
    if (k > 0) computed_.insert(k - 1);
    computed_.insert(k);
    computed_.insert(k + 1);
  }
  F_ = *computed_.rbegin();
  L_ = L;
  result_.analysis_level = L;
}

// Elements: w n and the Morton key at level F.
void OctreeRun::elements() {
  const geometry::TriangleMesh& mesh = mesh_;
  const std::size_t nv = nv_, nt = nt_;
  const int F = F_;
  const bool points = points_ = a_.variant_ == Variant::PointUniform;
  const std::size_t ne = ne_ = points ? nv : nt;
  if (points) {
    // Area-weighted average of the incident face normals; serial, so the sums are the same
    // for every thread count.
    for (const Eigen::Vector3i& f : mesh.triangles)
      if (f.minCoeff() < 0 || static_cast<std::size_t>(f.maxCoeff()) >= nv)
        throw InputError(kWhere, "a triangle refers to a vertex that does not exist");
    vertex_normals_ = geometry::vertexNormalSums(mesh);
  }
  int idx_bits = 1;
  while ((std::uint64_t{1} << idx_bits) < ne) ++idx_bits;
  idx_bits_ = idx_bits;
  const bool packed = packed_ = 3 * F + idx_bits <= 64;
  id_mask_ = (std::uint64_t{1} << std::min(idx_bits, 63)) - 1;
  keys_.resize(ne);
  if (!packed) ids_.resize(ne);
  const double ox = result_.origin.x(), oy = result_.origin.y(), oz = result_.origin.z();
  const double max_index = static_cast<double>((1ull << F) - 1), scale = (max_index + 1.0) / result_.root_size;
  const bool area = area_ = a_.variant_ == Variant::TriangleArea;
  wn_.resize(ne);
  std::atomic<bool> bad_index{false};
  // The hot loop, on raw pointers and one element kind at a time.
  const Eigen::Vector3f* const V = mesh.vertices.data();
  const Eigen::Vector3i* const T = mesh.triangles.data();
  const Eigen::Vector3f* const VN = vertex_normals_.data();
  std::uint64_t* const K = keys_.data();
  std::uint32_t* const I = ids_.data();
  WeightedNormal* const WN = wn_.data();
  const int nv_int = static_cast<int>(nv);
  par_.forRange(ne, 4096, [&](std::size_t b, std::size_t e) {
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
  vertex_normals_.clear();
  vertex_normals_.shrink_to_fit();
}

// Sort by key (stable: equal keys keep element order).
void OctreeRun::sortElements() {
  const std::size_t ne = ne_;
  if (packed_) {
    radixSortBits(keys_, scratch_, idx_bits_, idx_bits_ + 3 * F_, par_);
  } else {
    std::vector<std::pair<std::uint64_t, std::uint32_t>> pairs(ne);
    for (std::size_t i = 0; i < ne; ++i) pairs[i] = {keys_[i], ids_[i]};
    std::sort(pairs.begin(), pairs.end());
    for (std::size_t i = 0; i < ne; ++i) {
      keys_[i] = pairs[i].first;
      ids_[i] = pairs[i].second;
    }
    scratch_.resize(ne * 2);  // for the memory figure: the pairs' size
  }
  peak_ = std::max(peak_, buffersBytes());
  scratch_.clear();
  scratch_.shrink_to_fit();
}

// The finest level from the sorted elements in one pass: fixed chunks, each moved forward to
// a run start so that no run straddles two chunks; each chunk collects its runs (one buffer
// per chunk, not per node), then the chunks are concatenated in order.
void OctreeRun::finestLevel() {
  work_.resize(computed_.size());
  {
    std::size_t w = 0;
    for (int k : computed_) work_[w++].level = k;
  }
  const std::size_t ne = ne_;
  const bool area = area_;
  LevelWork& lw = work_.back();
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
  par_.forEach(chunks, 1, [&](std::size_t c) {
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
      out.sums.back().add(wn_[idAt(i)], area);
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
  peak_ = std::max(peak_, buffersBytes() + work_.back().bytes() + part_bytes);
}

// Each coarser computed level from the next finer one, then sigma at every level.
void OctreeRun::coarserLevels() {
  peak_ = std::max(peak_, buffersBytes() + work_.back().bytes());
  vertex_normals_.clear();
  vertex_normals_.shrink_to_fit();
  const std::size_t ne = ne_;
  for (std::size_t w = work_.size() - 1; w-- > 0;) {
    LevelWork& lw = work_[w];
    const LevelWork& fine = work_[w + 1];
    const int shift = 3 * (fine.level - lw.level);
    runStarts(fine.keys.size(), [&](std::size_t j) { return fine.keys[j] >> shift; }, par_, lw.child_begin);
    const std::size_t n = lw.child_begin.size() - 1;
    lw.keys.resize(n);
    lw.sums.assign(n, Sums{});
    lw.elem_begin.resize(n + 1);
    lw.elem_begin[n] = static_cast<std::uint32_t>(ne);
    par_.forEach(n, 2048, [&](std::size_t r_index) {
      const std::ptrdiff_t r = static_cast<std::ptrdiff_t>(r_index);
      const std::size_t b = lw.child_begin[static_cast<std::size_t>(r)], e = lw.child_begin[static_cast<std::size_t>(r) + 1];
      Sums a;
      for (std::size_t j = b; j < e; ++j) a.add(fine.sums[j]);
      lw.sums[static_cast<std::size_t>(r)] = a;
      lw.keys[static_cast<std::size_t>(r)] = fine.keys[b] >> shift;
      lw.elem_begin[static_cast<std::size_t>(r)] = fine.elem_begin[b];
    });
  }
  for (LevelWork& lw : work_) computeSigma(lw, par_);
}

// s (eq. 7) at the analysis levels.
void OctreeRun::sValues() {
  for (std::size_t w = 0; w < work_.size(); ++w) {
    LevelWork& lw = work_[w];
    if (!analysis_levels_.count(lw.level)) continue;
    const LevelWork& fine = work_[w + 1];  // level + 1, always computed
    const LevelWork* coarse = lw.level > 0 ? &work_[w - 1] : nullptr;  // level - 1
    const std::size_t n = lw.keys.size();
    lw.s.assign(n, 0.0f);
    std::vector<float> parent_sigma;
    if (coarse) {
      parent_sigma.resize(n);
      const std::size_t np = coarse->keys.size();
      par_.forEach(np, 2048, [&](std::size_t p) {
        for (std::size_t j = coarse->child_begin[p]; j < coarse->child_begin[p + 1]; ++j) parent_sigma[j] = coarse->sigma[p];
      });
    }
    par_.forEach(n, 2048, [&](std::size_t jj_index) {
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
}

// The result's nodes, every computed level.
void OctreeRun::outputNodes() {
  result_.levels.resize(work_.size());
  for (std::size_t w = 0; w < work_.size(); ++w) {
    const LevelWork& lw = work_[w];
    OctreeLevel& out = result_.levels[w];
    out.level = lw.level;
    out.cell_size = result_.cellSize(lw.level);
    out.has_s = !lw.s.empty();
    const std::size_t n = lw.keys.size();
    out.nodes.resize(n);
    par_.forEach(n, 2048, [&](std::size_t jj_index) {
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
}

// Histogram and threshold at level L, and the feature nodes.
void OctreeRun::threshold() {
  const LevelWork& lw = analysisLevelWork();
  const std::vector<float>& metric = a_.metric_ == Metric::S ? lw.s : lw.sigma;
  std::vector<double> values;
  values.reserve(lw.keys.size());
  for (std::size_t j = 0; j < lw.keys.size(); ++j)
    if (lw.sums[j].w > 0.0) values.push_back(metric[j]);
  result_.histogram = Histogram::of(values);
  const Histogram& h = result_.histogram;
  ChosenThreshold& th = result_.threshold;
  const ThresholdMode mode = a_.threshold_mode_;
  th.mode = mode;
  switch (mode) {
    case ThresholdMode::Value:
      th.method = "value";
      th.value = a_.threshold_value_;
      th.bin = th.value > h.max ? kHistogramBins + 1 : h.binOf(th.value);
      break;
    case ThresholdMode::Bin: th.method = "bin"; th.bin = a_.threshold_bin_; break;
    case ThresholdMode::Percentile:
      th.method = "percentile";
      th.bin = percentileBin(h, a_.threshold_percentile_);
      break;
    case ThresholdMode::Auto:
      th.method = a_.auto_method_.empty() ? std::string(kDefaultAutoMethod) : a_.auto_method_;
      th.bin = autoThresholdBin(h, th.method);
      break;
  }
  if (mode != ThresholdMode::Value) th.value = h.lowerEdge(th.bin);
  for (std::size_t j = 0; j < lw.keys.size(); ++j) {
    if (!(lw.sums[j].w > 0.0)) continue;
    const bool feature = mode == ThresholdMode::Value ? double(metric[j]) >= th.value : h.binOf(metric[j]) >= th.bin;
    if (feature) result_.feature_nodes.push_back(static_cast<std::uint32_t>(j));
  }
}

// Per-triangle and per-vertex s (level L), and the memory figure.
void OctreeRun::displayValues() {
  const geometry::TriangleMesh& mesh = mesh_;
  const std::size_t nt = nt_;
  OctreeAnalysisResult& result = result_;
  const LevelWork& lw = analysisLevelWork();
  result.triangle_s.assign(nt, 0.0f);
  result.vertex_s.assign(nv_, 0.0f);
  std::vector<float>& own = points_ ? result.vertex_s : result.triangle_s;
  const std::size_t n_l = lw.keys.size();
  par_.forEach(n_l, 2048, [&](std::size_t jj_index) {
    const std::ptrdiff_t jj = static_cast<std::ptrdiff_t>(jj_index);
    const std::size_t j = static_cast<std::size_t>(jj);
    for (std::size_t i = lw.elem_begin[j]; i < lw.elem_begin[j + 1]; ++i) own[idAt(i)] = lw.s[j];
  });
  if (points_) {
    par_.forEach(nt, 2048, [&](std::size_t t_index) {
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
    const bool serial = par_.threads() == 1;  // plain stores: no locked instructions
    par_.forRange(nt, 8192, [&](std::size_t tb, std::size_t te) {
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
  for (const auto& l : work_) work_bytes += l.bytes();
  peak_ = std::max(peak_, buffersBytes() + work_bytes + result_bytes);
  result.peak_bytes = peak_;
}

void OctreeRun::logSummary() const {
  const ChosenThreshold& th = result_.threshold;
  std::ostringstream msg;
  msg << kWhere << ": " << variantName(a_.variant_) << ", level " << L_ << (result_.level_derived ? " (derived)" : "")
      << ", cell " << result_.cellSize(L_) << " mm, " << analysisLevelWork().keys.size() << " nodes, "
      << result_.feature_nodes.size() << " feature nodes (" << metricName(a_.metric_) << " >= " << th.value << ", "
      << th.method << ")";
  log::detail(msg.str());
}

}  // namespace detail

void OctreeAnalysis::compute(OctreeAnalysisResult& result) {
  result = OctreeAnalysisResult{};
  if (!mesh_) throw InputError(kWhere, "no input mesh");
  const std::size_t nv = mesh_->vertices.size(), nt = mesh_->triangles.size();
  if (nt == 0) throw InputError(kWhere, "the mesh has no triangles");
  if (nt >= std::numeric_limits<std::uint32_t>::max() || nv >= std::numeric_limits<std::uint32_t>::max())
    throw InputError(kWhere, "the mesh has more than 2^32 triangles or vertices");
  if (!(cell_fraction_ > 0.0)) throw InputError(kWhere, "cell fraction must be > 0");
  const std::string method = auto_method_.empty() ? std::string(kDefaultAutoMethod) : auto_method_;
  if (threshold_mode_ == ThresholdMode::Auto) {
    const auto names = autoThresholdMethods();
    if (std::find(names.begin(), names.end(), method) == names.end())
      throw InputError(kWhere, "unknown automatic threshold method '" + method + "'");
  }
  if (threshold_mode_ == ThresholdMode::Bin && (threshold_bin_ < 1 || threshold_bin_ > kHistogramBins + 1))
    throw InputError(kWhere, "threshold bin must be in 1..257");

  detail::OctreeRun run(*this, result);
  run.boundsAndArea();
  run.phase("pass1");
  run.chooseLevels();
  run.elements();
  run.phase("elements");
  run.sortElements();
  run.phase("sort");
  run.finestLevel();
  run.coarserLevels();
  run.phase("reduce");
  run.sValues();
  run.phase("s");
  run.outputNodes();
  run.phase("nodes");
  run.threshold();
  run.phase("threshold");
  run.displayValues();
  run.phase("display");
  run.logSummary();
}

}  // namespace dingdent::analysis
