#include "dingdent/viz/rejection_summary.h"

#include <algorithm>
#include <cctype>
#include <map>

namespace dingdent::viz {

namespace {
// classification.bounds' certainty model names the evidence that weighed most against a
// rejected segment ("probability 0.03 that it is real, below 0.50 (weakest evidence:
// surround_coverage -2.1)"): what that evidence says, in the words of the shape bounds.
std::string evidenceKind(const std::string& feature) {
  static const std::vector<std::pair<const char*, const char*>> kinds = {
      {"depth_to_noise", "below the noise"},
      {"depth_to_scatter", "within the surface's scatter"},
      {"samples_across", "too few samples"},
      {"width_to_min_size", "smaller than the size range"},
      {"footprint_fill", "ragged: noise, not a bowl"},
      {"footprint_coverage", "ragged: noise, not a bowl"},
      {"compactness", "lines, not deformations"},
      {"surround_coverage", "on the scan's border"},
      {"dominance", "certainty too low"},
      {"steepness", "recesses or steps of the design"},
      {"depth_to_height", "pockets of the design"},
      {"area_to_min_disc", "a few samples, not a bowl"},
  };
  for (const auto& [name, kind] : kinds)
    if (feature == name) return kind;
  return "unlikely (" + feature + ")";
}
}  // namespace

std::string rejectionKind(const std::string& reason) {
  const std::string tag = "weakest evidence: ";
  if (const auto at = reason.find(tag); at != std::string::npos) {
    const auto begin = at + tag.size();
    const auto end = reason.find_first_of(" )", begin);
    return evidenceKind(reason.substr(begin, end == std::string::npos ? std::string::npos : end - begin));
  }
  // The phrases of DeformationBounds::rejectionReason and classification.bounds, in the order
  // they are tested there; what each says, short.
  static const std::vector<std::pair<const char*, const char*>> kinds = {
      {"on the scan's border", "on the scan's border"},
      {"below the smallest diameter", "smaller than the size range"},
      {"above the largest diameter", "larger than the size range"},
      {"below the minimum depth", "too shallow"},
      {"above the maximum depth", "too deep"},
      {"within the noise", "below the noise"},
      {"nothing stands out of the noise", "below the noise"},
      {"within the scatter", "within the surface's scatter"},
      {"below the minimum", "too small an area"},
      {"above the maximum", "too large an area"},
      {"elongated", "lines, not deformations"},
      {"too few samples", "too few samples"},
      {"ragged", "ragged: noise, not a bowl"},
      {"a pocket of the design", "pockets of the design"},
      {"a recess or step", "recesses or steps of the design"},
      {"rises and falls alike", "certainty too low"},
      {"the same deformation as", "duplicates of a kept one"},
      {"not measured", "not measured"},
  };
  for (const auto& [phrase, kind] : kinds)
    if (reason.find(phrase) != std::string::npos) return kind;
  std::string head;
  for (char c : reason) {
    if (std::isdigit(static_cast<unsigned char>(c)) || c == ':' || c == '(') break;
    head += c;
  }
  while (!head.empty() && (head.back() == ' ' || head.back() == ',')) head.pop_back();
  if (head.size() > 40) head = head.substr(0, 37) + "...";
  return head.empty() ? "other reasons" : head;
}

std::string RejectionCount::text() const { return std::to_string(count) + " " + kind; }

std::vector<RejectionCount> summariseRejections(const std::vector<std::string>& reasons, std::size_t max_lines) {
  std::map<std::string, std::size_t> by_kind;
  for (const auto& r : reasons) ++by_kind[rejectionKind(r)];
  std::vector<RejectionCount> out;
  for (const auto& [kind, n] : by_kind) out.push_back({kind, n});
  std::stable_sort(out.begin(), out.end(), [](const RejectionCount& a, const RejectionCount& b) { return a.count > b.count; });
  if (max_lines == 0) return {};
  if (out.size() > max_lines) {
    RejectionCount other{"other reasons", 0};
    for (std::size_t i = max_lines - 1; i < out.size(); ++i) other.count += out[i].count;
    out.resize(max_lines - 1);
    out.push_back(other);
  }
  return out;
}

}  // namespace dingdent::viz
