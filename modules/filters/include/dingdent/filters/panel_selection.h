#pragma once
// Panel selection: keeps the one connected surface of a raw scan that is the panel, and says
// what was left out (a wall behind it, a neighbouring panel across a gap, a table's objects, a
// far background). Shaped like PCL's segmentation classes: input cloud, one-line setters,
// compute().
//
// The method:
//   - connectivity is a region growing, as pcl::EuclideanClusterExtraction's, but with a
//     tolerance read from the data around each point instead of one fixed distance: point i
//     reaches every point within tolerance_factor x l_i, where l_i is the distance to its
//     local_k-th nearest neighbour, kept within [1, max_local_factor] x the cloud's mean point
//     spacing. Two points are joined when either reaches the other. A gap of missing data
//     wider than the sampling around it (the 3-7 mm between two panels, 50 mm and more to a
//     wall) separates; a sparse patch, a steep wall seen at a grazing angle or a stereo scan's
//     thinned spots do not, because there l_i is larger too. The cap keeps an isolated stray
//     point from bridging two surfaces. What distance cannot see: a gap narrower than the
//     tolerance (about 1.5 x the spacing by default) joins both sides; then they are analysed
//     as one surface, as before this step existed (docs/design.md, "The panel").
//   - components are labelled with a union-find over the neighbour grid's exact radius
//     searches (dingdent::filters::detail::NeighbourGrid), so no k-d tree is built;
//   - the panel is the component holding the point nearest to the seed, when a seed is given;
//     without a viewpoint, a component in front of the largest one when that is a background
//     behind it (src/panel_background.h: wholly on one side of its plane, max_gap from it, the
//     background showing around it on 2 of 4 sides), and then the scanner's side is known
//     (scanner_side); otherwise the largest: with a viewpoint, the one that looks largest from it (solid
//     angle, each point standing for spacing^2 of surface: a far background of many points
//     looks small), without one the one with the most points. Then, with a viewpoint, a
//     nearer component at least front_share as large is preferred when the largest one is a
//     background behind it: seen around it (points beyond its outline on at least 2 of 4
//     sides: a wall around the hole the panel hides, its clipped edges may miss two) and
//     nowhere nearer to it than max_gap (a wall stands tens of mm or more behind a panel; a
//     neighbouring panel beside it is across a seam of a few mm, and is left out as it is);
//   - then, with a viewpoint, other components are joined to the panel across gaps of missing
//     data (src/panel_gaps.h): at most max_gap wide, and a surface spanning the gap would be
//     seen at dropout_angle or more from the scanner, which loses such points (the far flank
//     of a crease, a pocket's side). The seam to a neighbour faces the scanner and stays a gap.
//     Components are compared by the order of their first point, so ties do not depend on
//     threads or timing.
//
// The kept cloud holds the panel's points in input order; the result lists every component
// left out, largest first, with its size and extent.
#include <Eigen/Core>

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "dingdent/geometry/cloud_fwd.h"

namespace dingdent::filters {

// One connected surface: how many points, the box around them (mm) and their centroid.
struct PanelComponent {
  std::size_t points = 0;
  Eigen::Vector3f min = Eigen::Vector3f::Zero(), max = Eigen::Vector3f::Zero();
  Eigen::Vector3f centroid = Eigen::Vector3f::Zero();
  double mean_range = 0.0;   // mean distance from the viewpoint (mm); 0 without one
  double solid_angle = 0.0;  // how large it looks from the viewpoint (sr): sum of spacing^2 / range^2
  Eigen::Vector3f extent() const { return max - min; }
};

struct PanelSelectionResult {
  CloudPtr panel;                         // the kept points, in input order
  std::vector<int> indices;               // their indices in the input cloud, ascending
  PanelComponent kept;
  std::vector<PanelComponent> left_out;   // every other component, most points first
  std::size_t left_out_points = 0;
  std::size_t non_finite = 0;             // non-finite input points (always left out)
  double tolerance_mm = 0.0;              // tolerance_factor x the mean spacing (the smallest reach)
  double max_tolerance_mm = 0.0;          // the largest reach any point had
  std::string decided_by;                 // "seed", "largest", "in front of the largest", "single surface"
  std::vector<PanelComponent> joined;     // components joined to the panel across missing data
  std::size_t joined_points = 0;
  double seed_distance_mm = 0.0;          // from the seed to the panel's nearest point, with a seed
  // Without a viewpoint, when the panel lies in front of a background (src/panel_background.h):
  // a point on the panel's side of it, along the background's normal. The scanner stood there.
  std::optional<Eigen::Vector3f> scanner_side;
};

class PanelSelection {
public:
  using Ptr = std::shared_ptr<PanelSelection>;
  using ConstPtr = std::shared_ptr<const PanelSelection>;

  void setInputCloud(const CloudConstPtr& cloud) { cloud_ = cloud; }
  const CloudConstPtr& getInputCloud() const { return cloud_; }

  // The cloud's mean point spacing (mm), e.g. RunContext::pointSpacing(); 0: measured here.
  void setPointSpacing(double spacing_mm) { spacing_ = spacing_mm; }
  double getPointSpacing() const { return spacing_; }

  // A point reaches its neighbours within this multiple of its local spacing.
  void setToleranceFactor(double factor) { tolerance_factor_ = factor; }
  double getToleranceFactor() const { return tolerance_factor_; }
  // The local spacing is the distance to the local_k-th nearest neighbour (3: the row
  // neighbours and the next row on a scanner's grid, including at a border).
  void setLocalK(int k) { local_k_ = k; }
  int getLocalK() const { return local_k_; }
  // The local spacing is at most this multiple of the mean spacing.
  void setMaxLocalFactor(double factor) { max_local_factor_ = factor; }
  double getMaxLocalFactor() const { return max_local_factor_; }

  // Where the scanner stood; without one the largest component is the panel.
  void setViewpoint(const std::optional<Eigen::Vector3f>& viewpoint) { viewpoint_ = viewpoint; }
  // A point on the panel; the component nearest to it is kept whatever its size.
  void setSeed(const std::optional<Eigen::Vector3f>& seed) { seed_ = seed; }
  // A nearer component inside the largest one's outline is the panel when it holds at least
  // this share of the largest one's size (solid angle; a mug on a table is smaller).
  void setFrontShare(double share) { front_share_ = share; }
  double getFrontShare() const { return front_share_; }

  // Two surfaces farther apart than this (mm) are never one panel; a nearer one is in front
  // of a larger one only when at least this far from it everywhere.
  void setMaxGap(double mm) { max_gap_ = mm; }
  double getMaxGap() const { return max_gap_; }
  // A gap across which a spanning surface would be seen at this incidence (degrees) or more
  // is missing data; 90 (or no viewpoint) joins nothing.
  void setDropoutAngle(double degrees) { dropout_angle_ = degrees; }
  double getDropoutAngle() const { return dropout_angle_; }

  // Throws dingdent::InputError when no cloud was set or a setting is out of range. An
  // empty cloud gives an empty result.
  PanelSelectionResult compute() const;

private:
  CloudConstPtr cloud_;
  double spacing_ = 0.0;
  double tolerance_factor_ = 1.5;
  int local_k_ = 3;
  double max_local_factor_ = 3.0;
  double front_share_ = 0.2;
  double max_gap_ = 20.0;
  double dropout_angle_ = 70.0;
  std::optional<Eigen::Vector3f> viewpoint_;
  std::optional<Eigen::Vector3f> seed_;
};

}  // namespace dingdent::filters
