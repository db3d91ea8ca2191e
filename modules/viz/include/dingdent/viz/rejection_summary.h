#pragma once
// The overview's legend for the rejected segments: one line per kind of reason with its
// count ("62 below the noise", "11 on the scan's border"), however many segments there are.
// A run on a real body panel rejects 90-115 segments; one line each made the legend the
// picture.
#include <cstddef>
#include <string>
#include <vector>

namespace dingdent::viz {

// The kind of a rejection reason written by classification.bounds ("0.031 mm deep, within the
// noise (0.040 mm) of the surface around it" -> "below the noise"); a reason of no known kind
// gives its words before the first figure or colon.
std::string rejectionKind(const std::string& reason);

struct RejectionCount {
  std::string kind;
  std::size_t count = 0;
  std::string text() const;  // "62 below the noise"
};

// The kinds by count (largest first, ties by name), at most max_lines: the smallest kinds
// beyond that are pooled into one "other reasons" line.
std::vector<RejectionCount> summariseRejections(const std::vector<std::string>& reasons, std::size_t max_lines);

}  // namespace dingdent::viz
