#pragma once
// Which side of the panel is its outside (ding versus dent) when the operator did not say.
// Order of evidence (docs/design.md, "Orientation: which side is outside"): --viewpoint; a PCD
// VIEWPOINT (PCL's default 0 0 0 1 0 0 0 only on an organised grid, a sensor's own frame); the
// file's normals or a mesh's winding, checked against the crown; for a cloud without normals,
// the scan's own hints of where its scanner stood (a camera's frame, filters/sensor_frame.h; a
// background behind the panel, found by filters.panel); the panel's crown
// (dingdent/filters/panel_crown.h); where it is too flat, the border's roll (its hem turns to
// the inside), then the side the scan's stray ranges lie on (dingdent/filters/range_tails.h);
// the least-principal-axis heuristic only where none of these decides.
#include <Eigen/Core>

#include <string>

#include "dingdent/filters/panel_crown.h"
#include "dingdent/filters/range_tails.h"
#include "dingdent/geometry/cloud_fwd.h"
#include "dingdent/geometry/triangle_mesh.h"
#include "dingdent/pipeline/run_context.h"

namespace dingdent::pipeline {

// The side the file's normals face (most of them, along the panel's normal axis), as a point
// two extents out on that side. Warns in one line naming --viewpoint when the crown is
// concave on that side; the normals' side is kept.
Eigen::Vector3f viewpointFromFileNormals(const Cloud& cloud);

// Warns in one line naming --viewpoint when the mesh's winding (its area-weighted facing)
// makes the crown concave; the winding is kept.
void checkWindingAgainstCrown(const geometry::TriangleMesh& mesh);

// When nothing else said: the crown's convex side, or, where the crown is too flat to decide,
// the side away from the border's roll, or away from the scan's stray range errors, or, where
// none of these decides, the heuristic's side (filters::heuristicViewpoint). Logs which
// decided and why, stores it in `viewpoint` and returns the position; *crown_out receives the
// crown's figures when given.
// `tail_sample` (the scan's points as read, filters::rangeTailSample), when not empty, is read
// after the roll (its stray ranges lie behind the surface); *tails_out receives that reading.
Eigen::Vector3f viewpointFromShape(const Cloud& cloud, Viewpoint& viewpoint, filters::PanelCrown* crown_out = nullptr,
                                   const std::vector<Eigen::Vector3f>* tail_sample = nullptr,
                                   filters::RangeTails* tails_out = nullptr);

// The viewpoint_source of a crown decision and of the fallback (report.json, the log).
inline const char* kCrownSource = "panel crown";
inline const char* kHeuristicSource = "heuristic (least principal axis, +z side)";
// The viewpoint_source when the crown was too flat and the border's roll decided.
inline const char* kRollSource = "panel border roll";
// The viewpoint_source when the scan's stray range errors decided (filters/range_tails.h).
inline const char* kRangeTailSource = "range errors behind the surface";
// The viewpoint_source when filters.panel found the panel in front of a background.
inline const char* kBackgroundSource = "the background behind the panel";
// The viewpoint_source of a sensor-frame cloud (filters::raysFromOriginOnPixelGrid).
inline const char* kSensorFrameSource = "sensor frame (rays from the origin on a pixel grid)";

}  // namespace dingdent::pipeline
