#pragma once
// The certainty a report carries: the probability that a reported deformation is real.
//
// A measured candidate (a region of classification.weighted that has the operator's size) is
// described by a few quantities with a stated meaning, each made independent of the scan's
// density and units by being a ratio:
//   depth_to_noise     log(depth / robust noise of the smoothed heights around it)
//   depth_to_scatter   log(depth / robust scatter of the unsmoothed mesh around it)
//   samples_across     log(width / mean mesh edge): how many samples the footprint spans
//   width_to_min_size  log(width / --min-size): where it sits in the range asked for
//   footprint_fill     share of its outline its half-depth footprint covers (a bowl: ~1)
//   compactness        narrower / wider extent (a line: small)
//   surround_coverage  share of the directions around it holding scanned surface
//   dominance          2 x weighted certainty - 1: how much its side outweighs the other
//   steepness          log(wall slope / a cosine bell's of its depth and width)
//   depth_to_height    log(depth / narrower extent): a pocket is deep for its width
//   footprint_coverage log((1 + samples above half its depth) / (1 + those a disc of half its
//                      width holds at the spacing)): how much of its upper half was sampled
//   is_ding            1 for a ding, 0 for a dent (stray points make dings, holes dents)
//   area_to_min_disc   log(area standing out of the noise band / pi min_size^2 / 16, the
//                      half-depth footprint of the smallest bell asked for): a few vertices
//                      spread over a few mm (a resampling pattern on a dense scan) are not a bowl
//   continuation       how far the surface around it keeps its depth on two opposite sides, over
//                      that depth (SegmentMeasurement::continuation): a design line goes on, a
//                      dent does not
// and the probability is a logistic function of them,
//   p = 1 / (1 + exp(-(b + sum_i w_i (x_i - mean_i) / scale_i))),
// fitted (certainty_fit.h) on labelled scans: the corpus's train split for the built-in
// model, a user's own labelled scans for theirs (`dingdent fit-certainty`). Logistic
// regression is calibrated on the data it was fitted on by construction (its score equations
// make the mean predicted probability equal the observed rate); whether it stays calibrated on
// unseen scans is what the reliability diagram of the test split shows.
#include <Eigen/Core>

#include <string>
#include <vector>

#include "dingdent/classification/deformation_classifier.h"

namespace dingdent::classification {

// 1 / (1 + exp(-z)), written so that neither branch overflows for |z| in the hundreds.
double logistic(double z);

// The quantities above for one measurement, in the order of evidenceNames().
const std::vector<std::string>& evidenceNames();
// Per quantity, the direction its stated meaning gives its weight: +1 more of it can only make
// a deformation more likely real (depth over the noise, the surround scanned, its side's
// dominance, its upper half sampled, its area out of the noise), -1 only less (a design line
// going on past it), 0 no direction (a position in the size range, a shape ratio). The fit
// keeps each weight on its side (certainty_fit.h).
const std::vector<int>& evidenceDirections();
Eigen::VectorXd measureEvidence(const SegmentMeasurement& m, double spacing_mm, double min_size_mm);

struct CertaintyModel {
  std::vector<std::string> features;  // must equal evidenceNames() to be used
  double intercept = 0.0;
  Eigen::VectorXd weights, mean, scale;  // per feature; x is standardised as (x - mean) / scale
  std::string fitted_on;                 // what it was fitted on, for the report and the docs

  bool empty() const { return weights.size() == 0; }
  double logit(const Eigen::VectorXd& x) const;
  double probability(const Eigen::VectorXd& x) const;
  // The feature that lowers this candidate's logit most against the average candidate, and by
  // how much (a rejection names it: "probability 0.12 ...: weakest evidence depth_to_noise").
  std::size_t weakestEvidence(const Eigen::VectorXd& x) const;
};

}  // namespace dingdent::classification
