#include "dingdent/pipeline/unit_plausibility.h"

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "dingdent/common/error.h"
#include "dingdent/common/format.h"

namespace dingdent::pipeline {
namespace {

// A length for a message: "0.0015 mm", "1.52 mm", "740 mm".
std::string lengthText(double mm) {
  char text[64];
  std::snprintf(text, sizeof text, "%.3g mm", mm);
  return text;
}

// What the coordinates look like instead of millimetres: the unit whose reading makes the
// scan at least min_size across with a plausible spacing, and the option that gives it.
std::string looksLike(double extent_mm, double spacing_mm, double min_size_mm, double mm_per_unit) {
  const double metres = 1000.0 / mm_per_unit;  // how much larger the scan is when read as metres
  if (mm_per_unit < 1000.0 && extent_mm * metres >= min_size_mm && spacing_mm * metres >= kFinestPlausibleSpacingMm &&
      extent_mm * metres <= 100000.0)
    return "the coordinates look like metres: give --units m";
  return "these are not millimetres (nor metres): convert the scan to mm or m";
}

}  // namespace

void checkUnitsPlausible(const Cloud& cloud, const std::string& path, double min_size_mm, double mm_per_unit,
                         const std::string& units_source) {
  if (cloud.size() < kUnitCheckMinPoints) return;
  Eigen::Array3d lo = Eigen::Array3d::Constant(std::numeric_limits<double>::max()), hi = -lo;
  for (const auto& p : cloud.points) {
    const Eigen::Array3d q(p.x, p.y, p.z);
    lo = lo.min(q);
    hi = hi.max(q);
  }
  std::array<double, 3> sides = {hi.x() - lo.x(), hi.y() - lo.y(), hi.z() - lo.z()};
  std::sort(sides.begin(), sides.end());
  const double extent = sides[2];
  if (extent <= 0.0) return;  // all points identical: no surface, the stages say so
  // A scan is a surface: its points share about the area of the bounding box's two largest
  // sides (a line of points: the longest side alone).
  const double area = sides[1] > 0.0 ? sides[1] * sides[2] : extent * extent;
  const double spacing = std::sqrt(area / static_cast<double>(cloud.size()));
  const std::string count = std::to_string(cloud.size()) + " points";
  if (extent < min_size_mm)
    throw InputError(path, "in " + units_source + " the whole scan (" + count + ") is " + lengthText(extent) +
                               " across, smaller than --min-size " + lengthText(min_size_mm) + "; " +
                               looksLike(extent, spacing, min_size_mm, mm_per_unit));
  if (spacing < kFinestPlausibleSpacingMm)
    throw InputError(path, "in " + units_source + " the " + count + " are about " + lengthText(spacing) +
                               " apart, finer than any scanner samples; " +
                               looksLike(extent, spacing, min_size_mm, mm_per_unit));
}

}  // namespace dingdent::pipeline
