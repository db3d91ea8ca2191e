#pragma once
// The value at `fraction` of a sample's sorted order (the element nth_element puts at
// floor(fraction x n), the last for 1): the median at 0.5, without averaging the middle two.
// For the whole-scan readings of the filters module (the crown, the hem, the stray ranges).
// Internal to the filters module.
#include <algorithm>
#include <cstddef>
#include <vector>

namespace dingdent::filters::detail {

inline double quantile(std::vector<double> v, double fraction) {
  if (v.empty()) return 0.0;
  const std::size_t at = std::min(v.size() - 1, static_cast<std::size_t>(fraction * static_cast<double>(v.size())));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(at), v.end());
  return v[at];
}

}  // namespace dingdent::filters::detail
