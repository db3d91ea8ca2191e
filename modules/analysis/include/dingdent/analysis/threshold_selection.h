#pragma once
// Thresholds on the chapter's 256-bin histogram of a metric (s or sigma) over the occupied
// nodes of one octree level. Bins are numbered 1..256 (bin 1 = lowest values), equally wide
// between the level's minimum and maximum.
//
// Convention used by every function here: a threshold is a bin number b, and the feature
// nodes are the nodes in bins b..256, i.e. with value >= lowerEdge(b). A result of 257 means
// "no feature node"; 1 means "every node".
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace dingdent::analysis {

constexpr int kHistogramBins = 256;

struct Histogram {
  std::array<std::uint64_t, kHistogramBins> counts{};  // counts[b - 1] = nodes in bin b
  double min = 0.0;
  double max = 0.0;

  // Builds the histogram of `values` between their min and max.
  static Histogram of(const std::vector<double>& values);

  double binWidth() const { return (max - min) / kHistogramBins; }
  // The bin (1..256) holding `value`; values below min fall in bin 1, above max in 256.
  int binOf(double value) const;
  // The smallest value of bin b (b = 1..257; 257 gives max, "above everything").
  double lowerEdge(int bin) const;
  std::uint64_t count(int bin) const { return counts[static_cast<std::size_t>(bin - 1)]; }
  std::uint64_t total() const;
};

// The bin whose lower edge first reaches `percentile` (0..100) of the nodes: the smallest b
// such that bins 1..b-1 hold at least percentile % of all nodes. 90 keeps about the top 10 %.
int percentileBin(const Histogram& h, double percentile);

// Otsu (1979): the split maximising the between-class variance of bin indices; returns the
// first bin of the upper class. 257 when the histogram has fewer than two non-empty bins.
int otsuBin(const Histogram& h);

// Zack's triangle method (1977), for a skewed histogram with its long tail on the high
// side: the line from the highest bin (peak) to one bin past the last non-empty bin; the
// bin of largest vertical gap below that line is the knee, the threshold is the bin after it.
int triangleBin(const Histogram& h);

// A robust noise floor: median + k * 1.4826 * MAD of the values, both read from the
// histogram with linear interpolation inside bins; returns the bin holding that value
// (its value, in `value_out` when given).
int noiseFloorBin(const Histogram& h, double k, double* value_out = nullptr);

// The methods `auto` can use, by name: "otsu", "triangle", "noise_floor" (k = kNoiseFloorK),
// "triangle_floor" (the higher of triangle and noise_floor; noise_floor alone when the
// triangle method finds no knee, i.e. returns 257). The default, triangle_floor,
// was chosen on synthetic panels (docs/analysis.md).
std::vector<std::string> autoThresholdMethods();
// Throws std::invalid_argument for an unknown name.
int autoThresholdBin(const Histogram& h, const std::string& method);
extern const char* const kDefaultAutoMethod;
extern const double kNoiseFloorK;  // 2.5

}  // namespace dingdent::analysis
