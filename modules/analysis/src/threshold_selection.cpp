#include "dingdent/analysis/threshold_selection.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace dingdent::analysis {

const char* const kDefaultAutoMethod = "triangle_floor";
const double kNoiseFloorK = 2.5;

Histogram Histogram::of(const std::vector<double>& values) {
  Histogram h;
  if (values.empty()) return h;
  h.min = *std::min_element(values.begin(), values.end());
  h.max = *std::max_element(values.begin(), values.end());
  for (double v : values) ++h.counts[static_cast<std::size_t>(h.binOf(v) - 1)];
  return h;
}

int Histogram::binOf(double value) const {
  const double w = binWidth();
  if (!(w > 0.0)) return 1;
  const double u = std::floor((value - min) / w);
  if (!(u >= 0.0)) return 1;
  if (u >= kHistogramBins - 1) return kHistogramBins;
  return static_cast<int>(u) + 1;
}

double Histogram::lowerEdge(int bin) const {
  if (bin >= kHistogramBins + 1) return max;
  if (bin <= 1) return min;
  return min + (bin - 1) * binWidth();
}

std::uint64_t Histogram::total() const {
  std::uint64_t n = 0;
  for (auto c : counts) n += c;
  return n;
}

int percentileBin(const Histogram& h, double percentile) {
  const double n = static_cast<double>(h.total());
  if (n == 0) return kHistogramBins + 1;
  const double p = std::clamp(percentile, 0.0, 100.0);
  const double need = p / 100.0 * n;
  double below = 0.0;
  for (int b = 1; b <= kHistogramBins; ++b) {
    if (below >= need) return b;
    below += static_cast<double>(h.count(b));
  }
  return kHistogramBins + 1;
}

int otsuBin(const Histogram& h) {
  double n = 0.0, sum = 0.0;
  for (int b = 1; b <= kHistogramBins; ++b) {
    n += static_cast<double>(h.count(b));
    sum += b * static_cast<double>(h.count(b));
  }
  int best = kHistogramBins + 1;
  double best_var = -1.0;
  double n0 = 0.0, sum0 = 0.0;
  for (int t = 2; t <= kHistogramBins; ++t) {  // lower class = bins 1..t-1
    n0 += static_cast<double>(h.count(t - 1));
    sum0 += (t - 1) * static_cast<double>(h.count(t - 1));
    const double n1 = n - n0;
    if (n0 <= 0.0 || n1 <= 0.0) continue;
    const double d = sum0 / n0 - (sum - sum0) / n1;
    const double between = n0 * n1 * d * d;
    if (between > best_var) {
      best_var = between;
      best = t;
    }
  }
  return best;
}

int triangleBin(const Histogram& h) {
  int peak = 0, last = 0;
  std::uint64_t peak_count = 0;
  for (int b = 1; b <= kHistogramBins; ++b) {
    if (h.count(b) > peak_count) {
      peak_count = h.count(b);
      peak = b;
    }
    if (h.count(b) > 0) last = b;
  }
  if (peak == 0 || peak == last) return kHistogramBins + 1;
  // Line from (peak, peak_count) to (last + 1, 0).
  const double x0 = peak, y0 = static_cast<double>(peak_count), x1 = last + 1;
  int knee = peak;
  double best_gap = 0.0;
  for (int b = peak + 1; b <= last; ++b) {
    const double line = y0 * (x1 - b) / (x1 - x0);
    const double gap = line - static_cast<double>(h.count(b));
    if (gap > best_gap) {
      best_gap = gap;
      knee = b;
    }
  }
  return knee + 1;
}

namespace {

// The value below which a fraction q of the histogram's mass lies, mass spread evenly
// inside each bin.
double quantile(const Histogram& h, double q) {
  const double n = static_cast<double>(h.total());
  const double need = q * n;
  double cum = 0.0;
  for (int b = 1; b <= kHistogramBins; ++b) {
    const double c = static_cast<double>(h.count(b));
    if (c > 0 && cum + c >= need) {
      const double frac = std::clamp((need - cum) / c, 0.0, 1.0);
      return h.lowerEdge(b) + frac * h.binWidth();
    }
    cum += c;
  }
  return h.max;
}

// Mass of the histogram below value x, mass spread evenly inside each bin.
double massBelow(const Histogram& h, double x) {
  const double w = h.binWidth();
  if (!(w > 0.0)) return x >= h.min ? static_cast<double>(h.total()) : 0.0;
  double m = 0.0;
  for (int b = 1; b <= kHistogramBins; ++b) {
    const double lo = h.lowerEdge(b);
    const double c = static_cast<double>(h.count(b));
    if (x >= lo + w) {
      m += c;
    } else {
      if (x > lo) m += c * (x - lo) / w;
      break;
    }
  }
  return m;
}

}  // namespace

int noiseFloorBin(const Histogram& h, double k, double* value_out) {
  const double n = static_cast<double>(h.total());
  if (n == 0) {
    if (value_out) *value_out = h.max;
    return kHistogramBins + 1;
  }
  const double median = quantile(h, 0.5);
  // MAD: the half-width d with half of the mass inside [median - d, median + d].
  double lo = 0.0, hi = std::max(h.max - h.min, 0.0);
  for (int it = 0; it < 80; ++it) {
    const double d = 0.5 * (lo + hi);
    const double inside = massBelow(h, median + d) - massBelow(h, median - d);
    if (inside >= 0.5 * n) hi = d; else lo = d;
  }
  const double mad = hi;
  const double value = median + k * 1.4826 * mad;
  if (value_out) *value_out = value;
  if (value > h.max) return kHistogramBins + 1;
  return h.binOf(value);
}

std::vector<std::string> autoThresholdMethods() {
  return {"otsu", "triangle", "noise_floor", "triangle_floor"};
}

int autoThresholdBin(const Histogram& h, const std::string& method) {
  if (method == "otsu") return otsuBin(h);
  if (method == "triangle") return triangleBin(h);
  if (method == "noise_floor") return noiseFloorBin(h, kNoiseFloorK);
  if (method == "triangle_floor") {
    // The triangle method has no knee when the peak is the highest non-empty bin (257):
    // then the noise floor alone decides.
    const int tri = triangleBin(h), floor = noiseFloorBin(h, kNoiseFloorK);
    return tri > kHistogramBins ? floor : std::max(tri, floor);
  }
  throw std::invalid_argument("unknown automatic threshold method '" + method +
                              "' (otsu, triangle, noise_floor, triangle_floor)");
}

}  // namespace dingdent::analysis
