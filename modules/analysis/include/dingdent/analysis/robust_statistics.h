#pragma once
// Median and MAD, the robust noise figure both baselines threshold with.
#include <vector>

namespace dingdent::analysis {

struct RobustSpread {
  double median = 0.0;
  double sigma = 0.0;  // 1.4826 x the median absolute deviation: sigma for Gaussian data
};

// NaNs are ignored; an empty input gives zeros.
RobustSpread robustSpread(std::vector<double> values);

}  // namespace dingdent::analysis
