#include "dingdent/classification/certainty_model.h"

#include <algorithm>
#include <cmath>

namespace dingdent::classification {
namespace {
// Ratios are read on a log scale: a dent 40x the noise is not 8x as convincing as one 5x
// it. A floor keeps zero depths and zero noise (a perfectly synthetic surface) finite.
double logRatio(double a, double b) {
  constexpr double kFloor = 1e-6;
  return std::log(std::max(a, kFloor) / std::max(b, kFloor));
}
// The samples above half its depth against those a disc of half its width holds at this
// spacing (pi/16 x (width / spacing)^2): how much of its upper half the scan actually sampled.
// A count alone would say "few" of every deformation on a coarse scan, and would repeat
// samples_across; the ratio means the same at every density.
double footprintCoverage(const SegmentMeasurement& m, double spacing_mm) {
  const double across = m.width_mm / std::max(spacing_mm, 1e-6);
  return std::log((1.0 + static_cast<double>(m.footprint_points)) / (1.0 + M_PI / 16.0 * across * across));
}
// Each quantity with the direction its stated meaning gives its weight (evidenceDirections),
// in the order measureEvidence fills them: one table, so the two cannot drift apart.
struct Evidence {
  const char* name;
  int direction;
};
constexpr Evidence kEvidence[] = {
    {"depth_to_noise", +1},    {"depth_to_scatter", +1},  {"samples_across", 0},     {"width_to_min_size", 0},
    {"footprint_fill", 0},     {"compactness", 0},        {"surround_coverage", +1}, {"dominance", +1},
    {"steepness", 0},          {"depth_to_height", 0},    {"footprint_coverage", +1}, {"is_ding", 0},
    {"area_to_min_disc", +1},  {"continuation", -1}};
}  // namespace

const std::vector<std::string>& evidenceNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const Evidence& e : kEvidence) out.emplace_back(e.name);
    return out;
  }();
  return names;
}

const std::vector<int>& evidenceDirections() {
  static const std::vector<int> directions = [] {
    std::vector<int> out;
    for (const Evidence& e : kEvidence) out.push_back(e.direction);
    return out;
  }();
  return directions;
}

Eigen::VectorXd measureEvidence(const SegmentMeasurement& m, double spacing_mm, double min_size_mm) {
  Eigen::VectorXd x(static_cast<Eigen::Index>(evidenceNames().size()));
  const double narrower = m.height_mm > 0.0 ? m.height_mm : m.width_mm;
  x << logRatio(m.depth_mm, m.noise_mm), logRatio(m.depth_mm, m.surface_noise_mm), logRatio(m.width_mm, spacing_mm),
      logRatio(m.width_mm, min_size_mm), m.footprint_fill, m.width_mm > 0.0 ? m.height_mm / m.width_mm : 0.0,
      m.surround_coverage, 2.0 * m.weighted_certainty - 1.0, logRatio(m.steepness, 1.0), logRatio(m.depth_mm, narrower),
      footprintCoverage(m, spacing_mm), m.weighted_type == report::DeformationType::Ding ? 1.0 : 0.0,
      logRatio(m.area_mm2, M_PI / 16.0 * min_size_mm * min_size_mm), m.continuation;
  return x;
}

double CertaintyModel::logit(const Eigen::VectorXd& x) const {
  return intercept + (weights.array() * (x - mean).array() / scale.array()).sum();
}

double logistic(double z) { return z >= 0.0 ? 1.0 / (1.0 + std::exp(-z)) : std::exp(z) / (1.0 + std::exp(z)); }

double CertaintyModel::probability(const Eigen::VectorXd& x) const { return logistic(logit(x)); }

std::size_t CertaintyModel::weakestEvidence(const Eigen::VectorXd& x) const {
  const Eigen::VectorXd contribution = weights.array() * (x - mean).array() / scale.array();
  Eigen::Index weakest = 0;
  contribution.minCoeff(&weakest);
  return static_cast<std::size_t>(weakest);
}

}  // namespace dingdent::classification
