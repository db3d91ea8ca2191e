#pragma once
// Fitting the certainty model (certainty_model.h): L2-regularised logistic regression by
// iteratively reweighted least squares (Newton's method on the log-likelihood), on features
// standardised to zero mean and unit scale so that one ridge weight means the same for all.
// Newton converges in a handful of iterations at these sizes (thousands of candidates, a
// dozen features) and, unlike gradient descent, needs no step size to tune.
#include <Eigen/Core>

#include <string>
#include <vector>

#include "dingdent/classification/certainty_model.h"

namespace dingdent::classification {

struct CertaintyFitSettings {
  double ridge = 1.0;          // L2 weight on the standardised weights (not on the intercept)
  // Per feature +1 / -1: its weight is kept >= 0 / <= 0 (0 or empty: free). Two quantities
  // that say nearly the same (depth over the smoothed and over the unsmoothed noise) can
  // otherwise take weights of opposite signs that cancel on the scans fitted on and not on
  // others (a dense scan's resampling pattern, shallow for its noise, then read as real). A
  // weight that leaves its side is held at 0 and the rest refitted (an active set), until none
  // does.
  std::vector<int> directions;
  int max_iterations = 50;
  double tolerance = 1e-9;     // stop when the largest Newton step is below this
};

struct CertaintyFitResult {
  CertaintyModel model;
  int iterations = 0;
  double log_loss = 0.0;       // mean negative log-likelihood on the fitted rows
};

// rows: one candidate per row (columns in `names` order); labels: 1 real, 0 not. Throws
// std::invalid_argument when the rows are empty, sizes disagree, or only one class occurs.
CertaintyFitResult fitCertaintyModel(const Eigen::MatrixXd& rows, const std::vector<int>& labels,
                                     const std::vector<std::string>& names, const CertaintyFitSettings& settings = {});

// Out-of-fold probabilities: the rows' groups (scenes: candidates of one scan are not
// independent) are dealt to `folds` folds in turn (group g to fold g mod folds, groups
// numbered 0.. in the order given), and each row's probability comes from the model fitted on
// the other folds. How the model does on scans it was not fitted on, from the training scans
// alone: what a choice (the ridge, the features) is made on, never the test split. A fold
// whose training rows hold one class only leaves its rows' probabilities NaN.
std::vector<double> crossValidatedProbabilities(const Eigen::MatrixXd& rows, const std::vector<int>& labels,
                                                const std::vector<int>& groups, int folds,
                                                const std::vector<std::string>& names, const CertaintyFitSettings& settings = {});

}  // namespace dingdent::classification
