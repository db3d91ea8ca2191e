#include "dingdent/pipeline/outside.h"

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cmath>

#include "dingdent/common/format.h"
#include "dingdent/common/log.h"
#include "dingdent/filters/normal_estimation.h"
#include "dingdent/geometry/pcl_conversion.h"

namespace dingdent::pipeline {
namespace {

// One line, because a file whose normals face the concave side may be right (a sill, a
// panel seen from inside on purpose): the operator is told how to overrule it, not stopped.
void warnIfConcave(const filters::PanelCrown& crown, float side, const std::string& evidence) {
  if (!crown.decided || side * crown.outside.dot(crown.axis) >= 0.0f) return;
  log::warn("the " + evidence + " face the panel's concave side (" + crown.describe() +
            "); kept. If the outside is the convex side, give --viewpoint X,Y,Z");
}

// A panel too flat for its crown whose outside other evidence gave (`why`, for the log): the
// viewpoint two extents out on that side, stored with its source and logged.
Eigen::Vector3f besideAFlatCrown(const filters::PanelCrown& crown, const Eigen::Vector3f& outside, const char* source,
                                 const std::string& why, Viewpoint& viewpoint) {
  viewpoint = {crown.viewpointOn(outside), source};
  const Eigen::Vector3f& toward = *viewpoint.position;
  log::info("no viewpoint given and the panel too flat to tell its outside (" + crown.describe() + "), but " + why +
            ", so the outside is toward " + pointText(toward.x(), toward.y(), toward.z()) +
            " (use --viewpoint X,Y,Z to say otherwise)");
  return toward;
}

}  // namespace

Eigen::Vector3f viewpointFromFileNormals(const Cloud& cloud) {
  const filters::PanelCrown crown = filters::estimatePanelCrown(cloud);
  // A majority vote, not a sum: a few wild normals at the scan's edge must not outvote it.
  std::size_t along = 0, against = 0;
  for (const auto& p : cloud.points) {
    const float d = p.getNormalVector3fMap().dot(crown.axis);
    if (d > 0.0f) ++along;
    else if (d < 0.0f) ++against;
  }
  const float side = along >= against ? 1.0f : -1.0f;
  warnIfConcave(crown, side, "file's normals");
  return crown.viewpointOn(side * crown.axis);
}

void checkWindingAgainstCrown(const geometry::TriangleMesh& mesh) {
  const filters::PanelCrown crown = filters::estimatePanelCrown(*geometry::cloudFromMeshVertices(mesh));
  double facing = 0.0;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) facing += mesh.faceNormalScaled(t).dot(crown.axis);
  warnIfConcave(crown, facing >= 0.0 ? 1.0f : -1.0f, "mesh's triangles (its winding)");
}

Eigen::Vector3f viewpointFromShape(const Cloud& cloud, Viewpoint& viewpoint, filters::PanelCrown* crown_out,
                                   const std::vector<Eigen::Vector3f>* tail_sample, filters::RangeTails* tails_out) {
  const filters::PanelCrown crown = filters::estimatePanelCrown(cloud);
  if (crown_out) *crown_out = crown;
  if (crown.decided) {
    viewpoint = {crown.viewpoint(), kCrownSource};
    const Eigen::Vector3f& toward = *viewpoint.position;
    log::info("no viewpoint given: the outside is the panel's convex side (" + crown.describe() + "), toward " +
              pointText(toward.x(), toward.y(), toward.z()) + " (use --viewpoint X,Y,Z if the panel is seen from inside)");
    return *viewpoint.position;
  }
  if (crown.roll_decided)
    return besideAFlatCrown(crown, crown.roll_outside, kRollSource, crown.describeRoll() + ": a hem rolls inward", viewpoint);
  const filters::RangeTails tails =
      tail_sample && !tail_sample->empty() ? filters::readRangeTails(*tail_sample) : filters::RangeTails{};
  if (tails_out) *tails_out = tails;
  if (tails.decided)
    return besideAFlatCrown(crown, tails.outside, kRangeTailSource,
                            tails.describe() + ": a sensor's stray ranges lie behind the surface", viewpoint);
  const Eigen::Vector3f vp = filters::heuristicViewpoint(cloud);
  viewpoint = {vp, kHeuristicSource};
  log::warn("no viewpoint given and the panel too flat to tell its outside (" + crown.describe() +
            "): assuming the scanner at " + pointText(vp.x(), vp.y(), vp.z()) +
            " mm, on the +z side of the cloud's least principal axis (use --viewpoint X,Y,Z)");
  return vp;
}

}  // namespace dingdent::pipeline
