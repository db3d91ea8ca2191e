#pragma once
// The gaps between the panel and the other connected surfaces of a scan, as the scanner saw
// them: how wide a gap is, and whether it is missing data rather than the panel's border.
// Internal to the filters module (used by PanelSelection).
//
// Why a gap can be missing data: a structured-light or stereo sensor loses the points where
// it sees the surface at a grazing angle (beyond about 65-80 degrees of incidence). A crease
// wall, a handle pocket's side or the far flank of a sharp line turns away from the scanner,
// its points are lost, and the panel falls apart into pieces that meet across a band of no
// data. Such a band is told from a real gap (the seam to a neighbouring panel, a cut-out's
// edge) by the surface that would span it: across a seam that surface faces the scanner as
// the panels do, so the sensor would have seen it had it been there; across a band of lost
// data it is seen edge-on. The spanning surface holds the chord from a rim point of one side
// to the nearest point of the other and the direction along the rim; its incidence is the
// angle between its normal and the scanner's ray.
#include <Eigen/Core>

#include <cstddef>
#include <memory>
#include <optional>

#include "dingdent/geometry/cloud_fwd.h"

namespace dingdent::filters::detail {

struct SurfaceIndex;  // a k-d tree over the surface's points

struct GapView {
  double width_mm = 0.0;                 // the shortest distance between the two surfaces
  double spanning_incidence_deg = 0.0;   // median over the rim: 90 is edge-on to the scanner
  std::size_t rim_points = 0;            // the other surface's points bordering the gap
};

// Measures gaps from one surface (the panel, or a piece joined to it) to others.
class GapMeter {
public:
  explicit GapMeter(CloudConstPtr surface);
  ~GapMeter();
  GapMeter(GapMeter&&) noexcept;
  GapMeter& operator=(GapMeter&&) noexcept;

  // The gap to `other` seen from the viewpoint, when it is at most max_width_mm wide and its
  // rim spans at least a few spacings (a rim of one point has no direction); nullopt
  // otherwise.
  std::optional<GapView> measure(const Cloud& other, const Eigen::Vector3f& viewpoint, double spacing,
                                 double max_width_mm) const;

  // Whether every point of `other` lies at least distance_mm from the surface.
  bool fartherThan(const Cloud& other, double distance_mm) const;

private:
  CloudConstPtr surface_;
  std::unique_ptr<SurfaceIndex> index_;
};

}  // namespace dingdent::filters::detail
