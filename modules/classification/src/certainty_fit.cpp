#include "dingdent/classification/certainty_fit.h"

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace dingdent::classification {
namespace {
void checkInput(const Eigen::MatrixXd& rows, const std::vector<int>& labels, const std::vector<std::string>& names) {
  if (rows.rows() == 0) throw std::invalid_argument("no candidates to fit the certainty on");
  if (static_cast<std::size_t>(rows.rows()) != labels.size() || static_cast<std::size_t>(rows.cols()) != names.size())
    throw std::invalid_argument("the candidates, their labels and the feature names disagree in size");
  const auto positives = std::count(labels.begin(), labels.end(), 1);
  if (positives == 0 || positives == static_cast<long>(labels.size()))
    throw std::invalid_argument("the candidates are all real or all false: nothing to tell apart");
}

// Standardisation: a constant feature gets scale 1 (its standardised value is then 0).
void standardise(const Eigen::MatrixXd& rows, CertaintyModel& model) {
  model.mean = rows.colwise().mean().transpose();
  model.scale.resize(rows.cols());
  for (Eigen::Index c = 0; c < rows.cols(); ++c) {
    const double sd = std::sqrt((rows.col(c).array() - model.mean(c)).square().mean());
    model.scale(c) = sd > 1e-12 ? sd : 1.0;
  }
}

double meanLogLoss(const Eigen::VectorXd& z, const std::vector<int>& labels) {
  double loss = 0.0;
  for (Eigen::Index i = 0; i < z.size(); ++i) {
    const double p = std::clamp(logistic(z(i)), 1e-15, 1.0 - 1e-15);
    loss -= labels[static_cast<std::size_t>(i)] ? std::log(p) : std::log(1.0 - p);
  }
  return loss / static_cast<double>(z.size());
}
// Newton's method (IRLS) from beta on the ridge-penalised log-likelihood, the `held` weights
// kept at 0. Returns the iterations taken.
int newton(const Eigen::MatrixXd& design, const Eigen::VectorXd& y, const Eigen::VectorXd& ridge, const std::vector<char>& held,
           const CertaintyFitSettings& settings, Eigen::VectorXd& beta) {
  const Eigen::Index k = design.cols();
  int iterations = 1;
  for (; iterations <= settings.max_iterations; ++iterations) {
    const Eigen::VectorXd p = (design * beta).unaryExpr([](double z) { return logistic(z); });
    const Eigen::VectorXd w = (p.array() * (1.0 - p.array())).max(1e-12).matrix();
    Eigen::VectorXd gradient = design.transpose() * (y - p) - ridge.cwiseProduct(beta);
    Eigen::MatrixXd hessian = design.transpose() * w.asDiagonal() * design;
    hessian.diagonal() += ridge;
    for (Eigen::Index c = 0; c < k; ++c) {
      if (!held[static_cast<std::size_t>(c)]) continue;
      hessian.row(c).setZero();
      hessian.col(c).setZero();
      hessian(c, c) = 1.0;
      gradient(c) = 0.0;
    }
    const Eigen::VectorXd step = hessian.ldlt().solve(gradient);
    beta += step;
    if (step.cwiseAbs().maxCoeff() < settings.tolerance) break;
  }
  return std::min(iterations, settings.max_iterations);
}
}  // namespace

CertaintyFitResult fitCertaintyModel(const Eigen::MatrixXd& rows, const std::vector<int>& labels,
                                     const std::vector<std::string>& names, const CertaintyFitSettings& settings) {
  checkInput(rows, labels, names);
  CertaintyFitResult result;
  CertaintyModel& model = result.model;
  model.features = names;
  standardise(rows, model);
  // The design matrix with a leading column of ones for the intercept.
  const Eigen::Index n = rows.rows(), k = rows.cols() + 1;
  Eigen::MatrixXd design(n, k);
  design.col(0).setOnes();
  design.rightCols(k - 1) = (rows.rowwise() - model.mean.transpose()).array().rowwise() / model.scale.transpose().array();
  Eigen::VectorXd y(n);
  for (Eigen::Index i = 0; i < n; ++i) y(i) = labels[static_cast<std::size_t>(i)] ? 1.0 : 0.0;
  Eigen::VectorXd ridge = Eigen::VectorXd::Constant(k, settings.ridge);
  ridge(0) = 0.0;

  std::vector<char> held(static_cast<std::size_t>(k), 0);  // weights held at 0 (their direction)
  Eigen::VectorXd beta = Eigen::VectorXd::Zero(k);
  for (;;) {
    result.iterations = newton(design, y, ridge, held, settings, beta);
    bool moved = false;
    for (Eigen::Index c = 1; c < k; ++c) {
      const auto d = static_cast<std::size_t>(c - 1);
      const int direction = d < settings.directions.size() ? settings.directions[d] : 0;
      if (direction == 0 || held[static_cast<std::size_t>(c)] || beta(c) * direction >= 0.0) continue;
      held[static_cast<std::size_t>(c)] = 1;
      beta(c) = 0.0;
      moved = true;
    }
    if (!moved) break;
  }
  model.intercept = beta(0);
  model.weights = beta.tail(k - 1);
  result.log_loss = meanLogLoss(design * beta, labels);
  return result;
}

std::vector<double> crossValidatedProbabilities(const Eigen::MatrixXd& rows, const std::vector<int>& labels,
                                                const std::vector<int>& groups, int folds,
                                                const std::vector<std::string>& names, const CertaintyFitSettings& settings) {
  checkInput(rows, labels, names);
  if (groups.size() != labels.size() || folds < 2) throw std::invalid_argument("cross-validation needs a group per row and 2+ folds");
  std::vector<double> out(labels.size(), std::numeric_limits<double>::quiet_NaN());
  for (int fold = 0; fold < folds; ++fold) {
    std::vector<Eigen::Index> train, held_out;
    for (std::size_t i = 0; i < labels.size(); ++i) (groups[i] % folds == fold ? held_out : train).push_back(static_cast<Eigen::Index>(i));
    if (held_out.empty() || train.empty()) continue;
    std::vector<int> train_labels;
    for (auto i : train) train_labels.push_back(labels[static_cast<std::size_t>(i)]);
    const auto positives = std::count(train_labels.begin(), train_labels.end(), 1);
    if (positives == 0 || positives == static_cast<long>(train_labels.size())) continue;
    const auto fit = fitCertaintyModel(rows(train, Eigen::all), train_labels, names, settings);
    for (auto i : held_out) out[static_cast<std::size_t>(i)] = fit.model.probability(rows.row(i).transpose());
  }
  return out;
}

}  // namespace dingdent::classification
