#include "border_roll.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>

#include "sample_quantile.h"

namespace dingdent::filters::detail {
namespace {

constexpr double kBandMm = 6.0;
constexpr double kInnerMm = 15.0;
constexpr int kSectors = 8;
constexpr int kMinSectors = 6;
constexpr std::size_t kMinSectorPoints = 5;
constexpr double kSectorStandardErrors = 2.0;
constexpr double kSectorShareOfDrop = 0.5;

// Each point's distance (mm) from the data's outline: the occupancy grid's distance, in
// cells (4-neighbour steps), from the nearest empty cell.
std::vector<double> outlineDistance(const std::vector<Eigen::Vector2d>& xy, double& cell) {
  Eigen::Vector2d lo = xy.front(), hi = xy.front();
  for (const auto& p : xy) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const Eigen::Vector2d size = hi - lo;
  cell = 2.0 * std::sqrt(std::max(size.x() * size.y(), 1e-6) / static_cast<double>(xy.size()));
  const int nx = static_cast<int>(size.x() / cell) + 3, ny = static_cast<int>(size.y() / cell) + 3;
  std::vector<int> steps(static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny), std::numeric_limits<int>::max());
  auto at = [&](const Eigen::Vector2d& p) {
    const int i = static_cast<int>((p.x() - lo.x()) / cell) + 1, j = static_cast<int>((p.y() - lo.y()) / cell) + 1;
    return static_cast<std::size_t>(j) * static_cast<std::size_t>(nx) + static_cast<std::size_t>(i);
  };
  std::vector<char> occupied(steps.size(), 0);
  for (const auto& p : xy) occupied[at(p)] = 1;
  std::deque<std::size_t> queue;
  for (std::size_t k = 0; k < steps.size(); ++k)
    if (!occupied[k]) steps[k] = 0, queue.push_back(k);
  while (!queue.empty()) {
    const std::size_t k = queue.front();
    queue.pop_front();
    const int i = static_cast<int>(k % static_cast<std::size_t>(nx)), j = static_cast<int>(k / static_cast<std::size_t>(nx));
    const int next[4][2] = {{i + 1, j}, {i - 1, j}, {i, j + 1}, {i, j - 1}};
    for (const auto& n : next) {
      if (n[0] < 0 || n[1] < 0 || n[0] >= nx || n[1] >= ny) continue;
      const std::size_t m = static_cast<std::size_t>(n[1]) * static_cast<std::size_t>(nx) + static_cast<std::size_t>(n[0]);
      if (steps[m] <= steps[k] + 1) continue;
      steps[m] = steps[k] + 1;
      queue.push_back(m);
    }
  }
  std::vector<double> distance(xy.size());
  for (std::size_t i = 0; i < xy.size(); ++i) distance[i] = cell * static_cast<double>(steps[at(xy[i])]);
  return distance;
}

}  // namespace

BorderRollReading readBorderRoll(const std::vector<Eigen::Vector2d>& xy, const std::vector<double>& residual, double noise) {
  BorderRollReading out;
  if (xy.size() < 100 || residual.size() != xy.size()) return out;
  double cell = 0.0;
  const std::vector<double> distance = outlineDistance(xy, cell);
  const double band = std::max(kBandMm, 2.0 * cell), inner = std::max(kInnerMm, 5.0 * cell);
  std::vector<double> inside;
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  for (const auto& p : xy) centre += p;
  centre /= static_cast<double>(xy.size());
  std::vector<double> sector_sum(kSectors, 0.0);
  std::vector<std::size_t> sector_count(kSectors, 0);
  double band_sum = 0.0;
  std::size_t band_count = 0;
  for (std::size_t i = 0; i < xy.size(); ++i) {
    if (distance[i] >= inner) inside.push_back(residual[i]);
    if (distance[i] > band) continue;
    const Eigen::Vector2d d = xy[i] - centre;
    const int s = std::clamp(static_cast<int>((std::atan2(d.y(), d.x()) + M_PI) / (2.0 * M_PI) * kSectors), 0, kSectors - 1);
    sector_sum[static_cast<std::size_t>(s)] += residual[i];
    ++sector_count[static_cast<std::size_t>(s)];
    band_sum += residual[i];
    ++band_count;
  }
  if (inside.size() < 20 || band_count < 20) return out;
  const double base = quantile(inside, 0.5);
  out.drop_mm = band_sum / static_cast<double>(band_count) - base;
  for (int s = 0; s < kSectors; ++s) {
    const std::size_t n = sector_count[static_cast<std::size_t>(s)];
    if (n < kMinSectorPoints) continue;
    ++out.sectors;
    const double v = sector_sum[static_cast<std::size_t>(s)] / static_cast<double>(n) - base;
    const bool same_side = (v > 0.0) == (out.drop_mm > 0.0);
    if (same_side && std::abs(v) >= kSectorStandardErrors * noise / std::sqrt(static_cast<double>(n)) &&
        std::abs(v) >= kSectorShareOfDrop * std::abs(out.drop_mm))
      ++out.sectors_agreeing;
  }
  out.decided = out.sectors >= kMinSectors && out.sectors_agreeing >= out.sectors - 1 && out.drop_mm != 0.0;
  return out;
}

}  // namespace dingdent::filters::detail
