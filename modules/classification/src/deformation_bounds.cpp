#include "dingdent/classification/deformation_bounds.h"

#include <cstdio>

namespace dingdent::classification {
namespace {
std::string format(const char* pattern, double a, double b) {
  char text[200];
  std::snprintf(text, sizeof text, pattern, a, b);
  return text;
}
}  // namespace

DeformationBounds DeformationBounds::fromSizeRange(double min_size_mm, double max_size_mm) {
  DeformationBounds b;
  b.min_diameter_mm = 0.7 * min_size_mm;
  b.max_diameter_mm = 1.5 * max_size_mm;
  b.min_depth_mm = 0.0;
  b.max_depth_mm = max_size_mm;
  b.min_depth_to_noise = 5.0;
  b.min_area_mm2 = 0.0;
  b.max_area_mm2 = 4.0 * max_size_mm * max_size_mm;
  b.min_compactness = 0.3;
  b.min_surround_coverage = 0.9;
  b.min_footprint_fill = 0.4;
  b.min_certainty = 0.75;
  return b;
}

std::string DeformationBounds::rejectionReason(const SegmentMeasurement& m) const {
  if (!m.problem.empty()) return m.problem;
  if (m.surround_coverage < min_surround_coverage)
    return format("on the scan's border: surface around it in only %.0f%% of the directions (needs %.0f%%)",
                  100.0 * m.surround_coverage, 100.0 * min_surround_coverage);
  if (m.width_mm < min_diameter_mm) return format("%.2f mm wide, below the smallest diameter %.2f mm", m.width_mm, min_diameter_mm);
  if (m.width_mm > max_diameter_mm) return format("%.1f mm wide, above the largest diameter %.1f mm", m.width_mm, max_diameter_mm);
  if (m.depth_mm < min_depth_mm) return format("%.3f mm deep, below the minimum depth %.3f mm", m.depth_mm, min_depth_mm);
  if (m.depth_mm > max_depth_mm) return format("%.2f mm deep, above the maximum depth %.2f mm", m.depth_mm, max_depth_mm);
  if (m.depth_mm < min_depth_to_noise * m.noise_mm)
    return format("%.3f mm deep, within the noise (%.3f mm) of the surface around it", m.depth_mm, m.noise_mm);
  if (m.area_mm2 < min_area_mm2) return format("area %.1f mm2 below the minimum %.1f mm2", m.area_mm2, min_area_mm2);
  if (m.area_mm2 > max_area_mm2) return format("area %.0f mm2 above the maximum %.0f mm2", m.area_mm2, max_area_mm2);
  if (m.width_mm > 0 && m.height_mm / m.width_mm < min_compactness)
    return format("elongated (%.2f of its width across, below %.2f): a line, not a deformation", m.height_mm / m.width_mm,
                  min_compactness);
  if (m.footprint_fill < min_footprint_fill)
    return format("ragged: its footprint fills %.0f%% of its outline (needs %.0f%%), noise rather than a bowl",
                  100.0 * m.footprint_fill, 100.0 * min_footprint_fill);
  if (m.weighted && m.weighted_certainty < min_certainty)
    return format("certainty %.2f below %.2f: the surface around it rises and falls alike", m.weighted_certainty, min_certainty);
  return "";
}

}  // namespace dingdent::classification
