#pragma once
// Which measured segments are deformations of the size asked for, and why the others are
// not (chapter 5.2's bounds, plus the shape and noise tests of ALGORITHM.md section 6).
#include <string>

#include "dingdent/classification/deformation_classifier.h"

namespace dingdent::classification {

struct DeformationBounds {
  double min_diameter_mm = 0.0;   // on the footprint's largest in-plane extent (width)
  double max_diameter_mm = 1e9;
  double min_depth_mm = 0.0;
  double max_depth_mm = 1e9;
  double min_depth_to_noise = 0.0;  // depth / noise of the surrounding surface
  double min_area_mm2 = 0.0;
  double max_area_mm2 = 1e18;
  double min_compactness = 0.0;     // height / width: character lines are long and thin
  double min_surround_coverage = 0.0;  // share of directions around it with scanned surface
  double min_footprint_fill = 0.0;  // a bowl fills its outline; a ragged path of noise does not
  double min_certainty = 0.0;       // 0.5 = either side equally likely

  // The defaults for an operator's diameter range [min_size, max_size]: footprints from half
  // the smallest to 1.5 x the largest diameter (the footprint is measured where the surface
  // leaves the noise band, so it reads smaller than the nominal diameter for shallow
  // profiles and larger at coarse voxels), depth at most the largest diameter, depth at
  // least 5 x the local noise, compactness >= 0.3, and scanned surface around the segment in
  // at least 11 of 12 directions (a segment on the scan's border has it on one side only; a
  // hole inside a deformation does not matter), a footprint filling at least 40% of its
  // outline, and a certainty of at least 0.75 (its side holds 3x the other's volume).
  static DeformationBounds fromSizeRange(double min_size_mm, double max_size_mm);

  // Empty when the measurement passes; otherwise one sentence saying which bound failed.
  std::string rejectionReason(const SegmentMeasurement& m) const;
};

}  // namespace dingdent::classification
