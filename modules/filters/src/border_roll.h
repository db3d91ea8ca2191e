#pragma once
// A panel's rolled border, read off the crown's fit (panel_crown.cpp): which side its edges
// turn to. Internal to the filters module; the result is part of filters::PanelCrown.
//
// Why it is evidence: a body panel's edge is hemmed or flanged toward its inside, so along the
// outline the surface drops away from the outside over the last few millimetres (a hem's
// radius; the corpus's panels roll 1-6 mm). A flat panel, which has no crown to read, still
// has that. A design line or a crop edge can drop too, but only in places: a roll goes all
// the way round.
//
// The method, on the crown's sampled points in its principal plane and their residuals from
// its quadric: an occupancy grid (cells twice the sample's mean spacing) and each cell's
// distance from the nearest empty one (the data's outline, holes included); the border band
// within kBandMm (at least 2 cells) of it, the inner points kInnerMm (at least 5 cells) or
// farther; the band's mean residual above the inner points' median, in 8 sectors around the
// centroid. Decided when at least 6 sectors hold 5 band points or more and all of them but
// one drop to the same side, each by at least 2 of its standard errors and half the whole
// band's drop. Train (viewpoint withheld): every panel so read had its side right (8 of 8;
// 7 of the 16 with a rolled border); over the band alone, without sectors, 36 of 57 panels
// without a roll read a side at all, 21 of them wrong.
#include <Eigen/Core>

#include <cstddef>
#include <vector>

namespace dingdent::filters::detail {

struct BorderRollReading {
  bool decided = false;
  double drop_mm = 0.0;   // the band's mean residual above the inner points' median (< 0: toward -axis)
  int sectors = 0;        // sectors with enough band points
  int sectors_agreeing = 0;
};

// xy: the points in the crown's principal plane (mm); residual: their heights above its
// quadric along its axis; noise: the residuals' robust sigma.
BorderRollReading readBorderRoll(const std::vector<Eigen::Vector2d>& xy, const std::vector<double>& residual, double noise);

}  // namespace dingdent::filters::detail
