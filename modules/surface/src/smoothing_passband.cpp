#include "dingdent/surface/smoothing_passband.h"

#include <algorithm>
#include <cmath>

namespace dingdent::surface {
namespace {
double gainPerIteration(bool taubin, double lambda, double mu, double k) {
  const double g = (1.0 - lambda * k) * (taubin ? (1.0 - mu * k) : 1.0);
  return std::abs(g);
}
}  // namespace

double umbrellaFrequency(double wavelength_mm, double mean_edge_mm) {
  if (!(wavelength_mm > 0.0) || !(mean_edge_mm > 0.0)) return 0.0;
  return 1.0 - std::cyl_bessel_j(0.0, 2.0 * M_PI * mean_edge_mm / wavelength_mm);
}

double smoothingGain(bool taubin, double lambda, double mu, int iterations, double diameter_mm, double mean_edge_mm) {
  const double g = gainPerIteration(taubin, lambda, mu, umbrellaFrequency(diameter_mm, mean_edge_mm));
  return std::pow(g, std::max(0, iterations));
}

int iterationsKeeping(double min_gain, bool taubin, double lambda, double mu, int iterations, double diameter_mm,
                      double mean_edge_mm) {
  if (iterations <= 0 || !(min_gain > 0.0)) return std::max(0, iterations);
  const double g = gainPerIteration(taubin, lambda, mu, umbrellaFrequency(diameter_mm, mean_edge_mm));
  if (g >= 1.0) return iterations;
  if (g <= 0.0) return 0;
  // g^n >= min_gain  <=>  n <= log(min_gain) / log(g); the epsilon keeps an exact power whole.
  const double n = std::floor(std::log(min_gain) / std::log(g) + 1e-9);
  return static_cast<int>(std::clamp(n, 0.0, static_cast<double>(iterations)));
}

}  // namespace dingdent::surface
