#pragma once
// Which measured segments are deformations of the size asked for, and why the others are
// not (chapter 5.2's bounds, plus the shape and noise tests of ALGORITHM.md section 6).
#include <cstddef>
#include <string>
#include <vector>

#include "dingdent/classification/deformation_classifier.h"

namespace dingdent::classification {

struct DeformationBounds {
  double min_diameter_mm = 0.0;   // on the footprint's largest in-plane extent (width)
  double max_diameter_mm = 1e9;
  double min_depth_mm = 0.0;
  double max_depth_mm = 1e9;
  double min_depth_to_noise = 0.0;  // depth / noise of the surrounding surface
  double min_depth_to_surface_noise = 0.0;  // depth / unsmoothed scatter (weighted)
  double min_area_mm2 = 0.0;
  double max_area_mm2 = 1e18;
  double min_compactness = 0.0;     // height / width: character lines are long and thin
  double min_surround_coverage = 0.0;  // share of directions around it with scanned surface
  std::size_t min_footprint_points = 0;  // fewer samples above half its depth cannot give a shape
  double min_footprint_fill = 0.0;  // a bowl fills its outline; a ragged path of noise does not
  double min_certainty = 0.0;       // 0.5 = either side equally likely
  double max_steepness = 1e9;        // walls steeper than a dent's: a recess or step in the design
  double max_depth_to_height = 1e9;  // a dent deeper than this share of its narrower extent: a pocket

  // The widest footprint kept by default, as a share of the largest diameter asked for.
  static constexpr double kMaxWidthToMaxSize = 1.3;

  // The defaults for an operator's diameter range [min_size, max_size]: widths from 0.7 x the
  // smallest to 1.3 x the largest diameter (the width is read at half depth: a cosine bell's
  // diameter, 0.78 x a Gaussian's, 1.25 x a hammer blow's, 1.47 x a flat bottom's), depth at most the largest diameter, depth at
  // least 5 x the local noise (and 5 x the unsmoothed scatter), compactness >= 0.3, and scanned surface around the segment in
  // at least 11 of 12 directions (a segment on the scan's border has it on one side only; a
  // hole inside a deformation does not matter), a footprint of at least 2 points filling at least 40% of its
  // outline, a certainty of at least 0.75 (its side holds 3x the other's volume) and walls at
  // most 3.5 x as steep as a cosine bell's (sheet metal dents are smooth; design recesses
  // have walls), and a dent's depth at most a quarter of its narrower extent (a handle pocket
  // is deeper; the steepest dent of the sweep set, 3 mm in 20 mm, reads 0.12; a ding may be a
  // tall spike).
  static DeformationBounds fromSizeRange(double min_size_mm, double max_size_mm);

  // Empty when the measurement passes; otherwise one sentence saying which bound failed.
  std::string rejectionReason(const SegmentMeasurement& m) const;
};

// For a list ranked best first: for each deformation, the index of an earlier one of the
// same type whose centroid lies within half the smaller of their widths (the same deformation
// seen by two detectors or from two segments), or -1.
std::vector<long> findDuplicates(const report::DeformationList& ranked);

}  // namespace dingdent::classification
