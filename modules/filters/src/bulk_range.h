#pragma once
// The range of the bulk of some values: 0.5 % cut off at either end, read on at most 65 536 of
// them. What a grid over a scan should span, so a few stray points far off do not stretch it.
#include <algorithm>
#include <cstddef>
#include <optional>
#include <utility>
#include <vector>

namespace dingdent::filters::detail {

// value(i) for i in [0, n), or nothing for an i to skip (a non-finite point). Empty when fewer
// than 200 values were read (too few to cut anything off).
template <class Value>
std::optional<std::pair<double, double>> bulkRange(std::size_t n, Value&& value) {
  std::vector<double> v;
  const std::size_t step = std::max<std::size_t>(1, n / 65536);
  for (std::size_t i = 0; i < n; i += step)
    if (const std::optional<double> x = value(i)) v.push_back(*x);
  if (v.size() < 200) return std::nullopt;
  const std::size_t k = v.size() / 200;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  const double low = v[k];
  std::nth_element(v.begin(), v.end() - 1 - static_cast<std::ptrdiff_t>(k), v.end());
  return std::make_pair(low, v[v.size() - 1 - k]);
}

}  // namespace dingdent::filters::detail
