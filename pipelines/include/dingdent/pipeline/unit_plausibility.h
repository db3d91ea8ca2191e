#pragma once
// A scan read in the wrong units is refused instead of analysed: PCL's own PCD files are in
// metres, and read as millimetres a 1.5 m scene is 1.5 mm across, which the voxel grid
// reduces to a handful of points and the run reports "0 deformations" with exit 0. What
// cannot be millimetres for the operator's size range is an InputError that says which
// units the coordinates look like and the option to give.
#include <string>

#include "dingdent/geometry/cloud_fwd.h"

namespace dingdent::pipeline {

// Scans with fewer points are not judged: a handful of points is no scanner's output (those
// are the degenerate cases of docs/deployment.md, decided by the stages).
inline constexpr std::size_t kUnitCheckMinPoints = 1000;
// A mean point spacing below this (mm) is finer than any scanner samples a panel.
inline constexpr double kFinestPlausibleSpacingMm = 0.005;  // 5 micrometres

// Throws InputError(path, ...) when `cloud` (already scaled to mm by `mm_per_unit`) is smaller
// across than min_size_mm, or its mean spacing (estimated from the extent and the point
// count) is below kFinestPlausibleSpacingMm. `units_source` names where the units came from
// ("the default (mm)", "--units m", "the file's header comment"), for the message.
void checkUnitsPlausible(const Cloud& cloud, const std::string& path, double min_size_mm, double mm_per_unit,
                         const std::string& units_source);

}  // namespace dingdent::pipeline
