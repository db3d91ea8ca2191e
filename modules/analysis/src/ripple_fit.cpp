#include "dingdent/analysis/ripple_fit.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>

#include "dingdent/analysis/robust_statistics.h"
#include "dingdent/common/error.h"

namespace dingdent::analysis {
namespace {

constexpr double kDirectionStepDeg = 3.0;
constexpr int kWavelengths = 48;
constexpr double kSampleSigmas = 3.0;  // residuals beyond this many robust sigmas: a deformation's
constexpr std::size_t kSearchSamples = 2000;

struct Sample {
  Eigen::Vector2d x;
  double r;
};

// The wave vector of a direction (degrees) and a wavelength (mm).
Eigen::Vector2d waveVector(double direction_deg, double wavelength) {
  const double a = direction_deg * M_PI / 180.0;
  return Eigen::Vector2d(std::cos(a), std::sin(a)) * (2.0 * M_PI / wavelength);
}

double power(const std::vector<Sample>& samples, const Eigen::Vector2d& k) {
  double s = 0.0, c = 0.0;
  for (const Sample& p : samples) {
    const double phase = k.dot(p.x);
    s += p.r * std::sin(phase);
    c += p.r * std::cos(phase);
  }
  return s * s + c * c;
}

// The plane of the mesh's two principal axes, through its centroid.
void principalPlane(const geometry::TriangleMesh& mesh, PlaneWave& wave) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& v : mesh.vertices) mean += v.cast<double>();
  mean /= static_cast<double>(mesh.vertices.size());
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const auto& v : mesh.vertices) {
    const Eigen::Vector3d d = v.cast<double>() - mean;
    scatter += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> axes(scatter);
  wave.origin = mean;
  wave.e0 = axes.eigenvectors().col(2);
  wave.e1 = axes.eigenvectors().col(1);
}

// The residuals within kSampleSigmas of their median, centred, at most max_samples evenly strided.
std::vector<Sample> robustSample(const geometry::TriangleMesh& mesh, const std::vector<double>& residuals,
                                 const PlaneWave& frame, std::size_t max_samples) {
  const RobustSpread spread = robustSpread(residuals);
  std::vector<std::size_t> kept;
  for (std::size_t v = 0; v < residuals.size(); ++v)
    if (std::isfinite(residuals[v]) && std::abs(residuals[v] - spread.median) <= kSampleSigmas * spread.sigma) kept.push_back(v);
  const std::size_t stride = std::max<std::size_t>(1, (kept.size() + max_samples - 1) / std::max<std::size_t>(1, max_samples));
  std::vector<Sample> samples;
  for (std::size_t i = 0; i < kept.size(); i += stride) {
    const Eigen::Vector3d d = mesh.vertices[kept[i]].cast<double>() - frame.origin;
    samples.push_back({Eigen::Vector2d(d.dot(frame.e0), d.dot(frame.e1)), residuals[kept[i]] - spread.median});
  }
  return samples;
}

// The periodogram's peak over the grid of directions and wavelengths, then refined around it.
Eigen::Vector2d periodogramPeak(const std::vector<Sample>& samples, double shortest, double longest) {
  const int directions = static_cast<int>(std::lround(180.0 / kDirectionStepDeg));
  const double ratio = std::pow(longest / shortest, 1.0 / (kWavelengths - 1));
  std::vector<double> grid(static_cast<std::size_t>(directions * kWavelengths));
#pragma omp parallel for schedule(dynamic)
  for (int g = 0; g < directions * kWavelengths; ++g)
    grid[static_cast<std::size_t>(g)] =
        power(samples, waveVector((g / kWavelengths) * kDirectionStepDeg, shortest * std::pow(ratio, g % kWavelengths)));
  const auto best = static_cast<int>(std::max_element(grid.begin(), grid.end()) - grid.begin());
  double direction = (best / kWavelengths) * kDirectionStepDeg, wavelength = shortest * std::pow(ratio, best % kWavelengths);
  double best_power = grid[static_cast<std::size_t>(best)];
  // Refined on a grid 6 x finer in both, one coarse step either side.
  const double d0 = direction, w0 = wavelength;
  for (int i = -6; i <= 6; ++i)
    for (int j = -6; j <= 6; ++j) {
      const double d = d0 + i * kDirectionStepDeg / 6.0, w = w0 * std::pow(ratio, j / 6.0);
      const double p = power(samples, waveVector(d, w));
      if (p > best_power) {
        best_power = p;
        direction = d;
        wavelength = w;
      }
    }
  return waveVector(direction, wavelength);
}

// a cos + b sin + c at wave vector k, least squares over the samples.
void fitWave(const std::vector<Sample>& samples, PlaneWave& wave) {
  Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
  for (const Sample& p : samples) {
    const double phase = wave.k.dot(p.x);
    const Eigen::Vector3d basis(std::cos(phase), std::sin(phase), 1.0);
    normal += basis * basis.transpose();
    rhs += basis * p.r;
  }
  const Eigen::Vector3d abc = normal.ldlt().solve(rhs);
  wave.a = abc[0];
  wave.b = abc[1];
  wave.c = abc[2];
}

}  // namespace

double PlaneWave::at(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d d = p - origin;
  const double phase = k.dot(Eigen::Vector2d(d.dot(e0), d.dot(e1)));
  return a * std::cos(phase) + b * std::sin(phase) + c;
}
double PlaneWave::amplitude() const { return std::hypot(a, b); }
double PlaneWave::wavelength() const { return k.norm() > 0.0 ? 2.0 * M_PI / k.norm() : 0.0; }
double PlaneWave::directionDeg() const {
  const double d = std::atan2(k.y(), k.x()) * 180.0 / M_PI;
  return std::fmod(d + 360.0, 180.0);
}

RippleFitResult RippleFit::compute() const {
  if (!mesh_ || mesh_->vertices.empty()) throw InputError("surface.ripple", "needs a non-empty mesh");
  if (!residuals_ || residuals_->size() != mesh_->vertices.size())
    throw InputError("surface.ripple", "needs one residual per mesh vertex");
  if (!(shortest_ > 0.0) || !(longest_ > shortest_)) throw InputError("surface.ripple", "needs 0 < shortest < longest wavelength");
  RippleFitResult result;
  principalPlane(*mesh_, result.wave);
  std::vector<Sample> samples = robustSample(*mesh_, *residuals_, result.wave, max_samples_);
  result.samples = samples.size();
  if (samples.size() < 50) return result;
  // At least two crests across the panel's narrower side: a longer wave is the panel's shape.
  double lo = samples.front().x.y(), hi = lo;
  for (const Sample& p : samples) {
    lo = std::min(lo, p.x.y());
    hi = std::max(hi, p.x.y());
  }
  const double longest = std::min(longest_, 0.5 * (hi - lo));
  if (!(longest > shortest_)) return result;
  // The peak is searched on a thinner sample (its cost is samples x directions x wavelengths);
  // the wave is fitted and judged on the whole one.
  std::vector<Sample> search;
  const std::size_t step = std::max<std::size_t>(1, samples.size() / kSearchSamples);
  for (std::size_t i = 0; i < samples.size(); i += step) search.push_back(samples[i]);
  result.wave.k = periodogramPeak(search, shortest_, longest);
  fitWave(samples, result.wave);
  std::vector<double> before, after;
  before.reserve(samples.size());
  after.reserve(samples.size());
  for (const Sample& p : samples) {
    before.push_back(p.r);
    const double phase = result.wave.k.dot(p.x);
    after.push_back(p.r - result.wave.a * std::cos(phase) - result.wave.b * std::sin(phase) - result.wave.c);
  }
  result.sigma_before = robustSpread(before).sigma;
  result.sigma_after = robustSpread(after).sigma;
  result.found = result.sigma_after <= (1.0 - min_reduction_) * result.sigma_before;
  return result;
}

}  // namespace dingdent::analysis
