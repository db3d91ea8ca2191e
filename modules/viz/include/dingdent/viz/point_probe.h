#pragma once
// What the viewer prints for a clicked point: the nearest mesh vertex's position, s,
// deviation and segment (and the deformation it belongs to), read from the run, not recomputed.
#include <Eigen/Core>

#include <string>

#include "dingdent/viz/run_folder.h"

namespace dingdent::viz {

// "(12.3, -4.5, 0.8) mm: s 0.0213, deviation -0.41 mm, segment 7 = #2 dent"; the parts the
// run has (no deviation in an older mesh.ply: left out). Without a mesh: the point alone.
std::string probePoint(const RunFolder& run, const Eigen::Vector3f& point);

}  // namespace dingdent::viz
