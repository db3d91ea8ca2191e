#include "dingdent/classification/deformation_bounds.h"

#include <algorithm>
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
  // The width is read at half depth, which is a cosine bell's diameter and 1.25 x a hammer
  // blow's: 1.3 x keeps both at the largest size asked for. A flat-bottomed dent reads 1.47 x
  // and is kept up to 0.88 x --max-size; a design feature's piece at 1.3-1.5 x --max-size is
  // not (on train and a second draw of its distributions, 1.5 -> 1.3: 327 -> 324 found, 56 -> 39
  // false; docs/results-notes.md, session 12).
  b.max_diameter_mm = kMaxWidthToMaxSize * max_size_mm;
  b.min_depth_mm = 0.0;
  b.max_depth_mm = max_size_mm;
  b.min_depth_to_noise = 5.0;
  b.min_depth_to_surface_noise = 5.0;
  b.min_area_mm2 = 0.0;
  b.max_area_mm2 = 4.0 * max_size_mm * max_size_mm;
  b.min_compactness = 0.3;
  b.min_surround_coverage = 0.9;
  b.min_footprint_points = 2;
  b.min_footprint_fill = 0.4;
  b.min_certainty = 0.75;
  b.max_steepness = 3.5;
  b.max_depth_to_height = 0.25;
  return b;
}

std::string DeformationBounds::rejectionReason(const SegmentMeasurement& m) const {
  if (!m.problem.empty()) return m.problem;
  if (m.surround_coverage < min_surround_coverage)
    return format("on the scan's border: surface around it in only %.0f%% of the directions (needs %.0f%%)",
                  100.0 * m.surround_coverage, 100.0 * min_surround_coverage);
  if (m.width_mm < min_diameter_mm) return format("%.2f mm wide, below the smallest diameter %.2f mm", m.width_mm, min_diameter_mm);
  if (m.width_mm > max_diameter_mm) return format("%.1f mm wide, above the largest diameter %.1f mm", m.width_mm, max_diameter_mm);
  // The operator's depth range is of the depth reported; the noise bounds below compare the
  // smoothed depth with the noise of the same smoothed heights.
  if (m.reportedDepth() < min_depth_mm)
    return format("%.3f mm deep, below the minimum depth %.3f mm", m.reportedDepth(), min_depth_mm);
  if (m.reportedDepth() > max_depth_mm)
    return format("%.2f mm deep, above the maximum depth %.2f mm", m.reportedDepth(), max_depth_mm);
  if (m.depth_mm < min_depth_to_noise * m.noise_mm)
    return format("%.3f mm deep, within the noise (%.3f mm) of the surface around it", m.depth_mm, m.noise_mm);
  if (m.weighted && m.depth_mm < min_depth_to_surface_noise * m.surface_noise_mm)
    return format("%.3f mm deep, within the scatter (%.3f mm) of the scanned surface around it", m.depth_mm, m.surface_noise_mm);
  if (m.area_mm2 < min_area_mm2) return format("area %.1f mm2 below the minimum %.1f mm2", m.area_mm2, min_area_mm2);
  if (m.area_mm2 > max_area_mm2) return format("area %.0f mm2 above the maximum %.0f mm2", m.area_mm2, max_area_mm2);
  if (m.width_mm > 0 && m.height_mm / m.width_mm < min_compactness)
    return format("elongated (%.2f of its width across, below %.2f): a line, not a deformation", m.height_mm / m.width_mm,
                  min_compactness);
  if (m.weighted && m.footprint_points < min_footprint_points)
    return format("only %.0f points above half its depth (needs %.0f): too few samples for a shape",
                  static_cast<double>(m.footprint_points), static_cast<double>(min_footprint_points));
  if (m.footprint_fill < min_footprint_fill)
    return format("ragged: its footprint fills %.0f%% of its outline (needs %.0f%%), noise rather than a bowl",
                  100.0 * m.footprint_fill, 100.0 * min_footprint_fill);
  if (m.weighted_type == report::DeformationType::Dent && m.height_mm > 0.0 && m.depth_mm > max_depth_to_height * m.height_mm)
    return format("%.2f of its width deep (at most %.2f): a pocket of the design, not a dent", m.depth_mm / m.height_mm,
                  max_depth_to_height);
  if (m.weighted && m.steepness > max_steepness)
    return format("walls %.1f x as steep as a smooth dent's (at most %.1f): a recess or step of the design", m.steepness,
                  max_steepness);
  if (m.weighted && m.weighted_certainty < min_certainty)
    return format("certainty %.2f below %.2f: the surface around it rises and falls alike", m.weighted_certainty, min_certainty);
  return "";
}

std::vector<long> findDuplicates(const report::DeformationList& ranked) {
  std::vector<long> of(ranked.size(), -1);
  for (std::size_t i = 0; i < ranked.size(); ++i)
    for (std::size_t j = 0; j < i && of[i] < 0; ++j) {
      if (of[j] >= 0 || ranked[j].type != ranked[i].type) continue;
      const double reach = 0.5 * std::min(ranked[i].width_mm, ranked[j].width_mm);
      if ((ranked[i].centroid - ranked[j].centroid).squaredNorm() < reach * reach) of[i] = static_cast<long>(j);
    }
  return of;
}

}  // namespace dingdent::classification
