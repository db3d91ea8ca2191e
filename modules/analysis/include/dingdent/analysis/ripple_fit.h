#pragma once
// A scanner's ripple, found in the residuals of a mesh from its smooth reference and given
// as one plane wave across the panel, so that it can be taken out before the deformations
// are looked for. Shaped like PCL's algorithm classes: input, setters, compute().
//
// Why: fringe-projection and stereo sensors add a periodic error to the range (a phase error
// at the fringe period; a correlation window's bias), tens of mm long and up to 2 mm high on
// the corpus's stereo scans. The reference quadric, fitted over --max-size, cannot follow it,
// so the ripple's crests flag as deformations and, in the classifier, raise the noise band
// around a real dent above the dent itself (train: 12 of 28 in-scope deformations found on
// stereo-rippled scenes). White noise varies sample to sample; the ripple is coherent over
// the whole panel: one direction, one wavelength, one phase. That coherence is what tells it
// from a deformation (local) and from a design line (one crest, not a train of them).
//
// The method:
//   - coordinates (u, v) in the plane of the mesh's two principal axes;
//   - a robust sample: the residuals within 3 robust sigmas of their median (a deformation
//     is left out of its own fit), at most max_samples of them, evenly strided;
//     the peak below is searched on 2 000 of them;
//   - the periodogram of the sample, |sum r e^{-i k.x}|^2, over directions every 3 degrees
//     and wavelengths log-spaced between the range's ends, then refined around its peak;
//   - the wave a cos(k.x) + b sin(k.x) + c by least squares at the peak;
//   - accepted only when it takes the robust sigma of the residuals down by at least
//     min_reduction (0.3: a third): a scan without ripple has no coherent wave, and a design
//     line or a deformation is no train of crests.
#include <Eigen/Core>

#include <cstddef>
#include <vector>

#include "dingdent/geometry/triangle_mesh.h"

namespace dingdent::analysis {

struct PlaneWave {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero(), e0 = Eigen::Vector3d::UnitX(), e1 = Eigen::Vector3d::UnitY();
  Eigen::Vector2d k = Eigen::Vector2d::Zero();  // wave vector in (e0, e1), rad/mm
  double a = 0.0, b = 0.0, c = 0.0;            // a cos(k.x) + b sin(k.x) + c
  double at(const Eigen::Vector3d& p) const;    // the wave's height at p (mm)
  double amplitude() const;
  double wavelength() const;                    // mm
  double directionDeg() const;                  // of k in (e0, e1), [0, 180)
};

struct RippleFitResult {
  bool found = false;
  PlaneWave wave;
  double sigma_before = 0.0, sigma_after = 0.0;  // robust sigma of the sample's residuals
  std::size_t samples = 0;
};

class RippleFit {
public:
  void setInputMesh(const geometry::TriangleMesh::ConstPtr& mesh) { mesh_ = mesh; }
  // Per vertex, the signed distance from the smooth reference (NaN where there is none).
  void setResiduals(const std::vector<double>* residuals) { residuals_ = residuals; }
  // The wavelengths searched (mm).
  void setWavelengthRange(double shortest, double longest) {
    shortest_ = shortest;
    longest_ = longest;
  }
  // The share of the residuals' robust sigma the wave must take away to be accepted.
  void setMinReduction(double share) { min_reduction_ = share; }
  void setMaxSamples(std::size_t n) { max_samples_ = n; }

  // Throws dingdent::InputError without a mesh, residuals of another size or a bad range.
  RippleFitResult compute() const;

private:
  geometry::TriangleMesh::ConstPtr mesh_;
  const std::vector<double>* residuals_ = nullptr;
  double shortest_ = 10.0, longest_ = 150.0;
  double min_reduction_ = 0.3;
  std::size_t max_samples_ = 20000;
};

}  // namespace dingdent::analysis
