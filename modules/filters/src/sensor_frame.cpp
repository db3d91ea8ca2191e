#include "dingdent/filters/sensor_frame.h"

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "stride_sample.h"

namespace dingdent::filters {
namespace {

constexpr double kInFrontShare = 0.98;
constexpr std::size_t kMinGroups = 8;
constexpr double kMinPointsPerGroup = 3.0;
constexpr double kMaxCoveredShare = 0.05;

// Whether the sorted ratios fall in groups a pixel's pitch apart (see the header): the groups
// together cover a small share of the ratios' span. Continuous ratios, however dense, form
// long runs that cover most of it.
bool onGrid(std::vector<double>& ratios, double tolerance) {
  if (ratios.size() < 2) return false;
  std::sort(ratios.begin(), ratios.end());
  std::size_t groups = 1;
  double covered = 0.0, group_start = ratios.front();
  for (std::size_t i = 1; i < ratios.size(); ++i) {
    if (ratios[i] - ratios[i - 1] <= tolerance) continue;
    covered += ratios[i - 1] - group_start;
    group_start = ratios[i];
    ++groups;
  }
  covered += ratios.back() - group_start;
  const double span = ratios.back() - ratios.front();
  return groups >= kMinGroups && static_cast<double>(ratios.size()) >= kMinPointsPerGroup * static_cast<double>(groups) &&
         covered <= kMaxCoveredShare * span;
}

}  // namespace

bool raysFromOriginOnPixelGrid(const Cloud& cloud, const SensorFrameSettings& settings) {
  const std::vector<Eigen::Vector3f> sample = detail::strideSample(cloud, settings.max_points);
  if (sample.size() < kMinGroups * kMinGroups) return false;
  std::vector<double> across, down;
  std::size_t in_front = 0;
  for (const Eigen::Vector3f& p : sample) {
    in_front += p.z() > 0.0f ? 1 : 0;
    if (p.z() == 0.0f) continue;
    across.push_back(static_cast<double>(p.x()) / static_cast<double>(p.z()));
    down.push_back(static_cast<double>(p.y()) / static_cast<double>(p.z()));
  }
  const double n = static_cast<double>(sample.size());
  if (static_cast<double>(std::max(in_front, sample.size() - in_front)) < kInFrontShare * n) return false;
  return onGrid(across, settings.tolerance) && onGrid(down, settings.tolerance);
}

}  // namespace dingdent::filters
