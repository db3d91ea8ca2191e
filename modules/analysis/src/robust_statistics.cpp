#include "dingdent/analysis/robust_statistics.h"

#include <algorithm>
#include <cmath>

namespace dingdent::analysis {
namespace {
double median(std::vector<double>& v) {
  const std::size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<long>(mid), v.end());
  double m = v[mid];
  if (v.size() % 2 == 0) m = 0.5 * (m + *std::max_element(v.begin(), v.begin() + static_cast<long>(mid)));
  return m;
}
}  // namespace

RobustSpread robustSpread(std::vector<double> values) {
  values.erase(std::remove_if(values.begin(), values.end(), [](double x) { return !std::isfinite(x); }), values.end());
  RobustSpread out;
  if (values.empty()) return out;
  out.median = median(values);
  for (double& x : values) x = std::abs(x - out.median);
  out.sigma = 1.4826 * median(values);
  return out;
}

}  // namespace dingdent::analysis
