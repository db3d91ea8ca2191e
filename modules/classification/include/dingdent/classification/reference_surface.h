#pragma once
// The undamaged surface a segment is measured against, fitted to the points around it.
// The chapter uses a plane. On a crowned panel the plane through a ring of points passes
// below (or above) the surface inside the ring by the sagitta, L^2 / 8R: 0.2 mm across 40 mm
// of a 1 m radius, as deep as the dents we look for, and always toward one side, so every
// segment on a convex panel reads as a ding. The quadric (z = a + bx + cy + dx^2 + exy + fy^2
// in the plane's frame) follows the panel's curvature inside the ring.
#include <Eigen/Core>

#include <vector>

#include "dingdent/classification/plane_fit.h"

namespace dingdent::classification {

enum class ReferenceKind { Plane, Quadric };

struct ReferenceSurface {
  ReferenceKind kind = ReferenceKind::Plane;
  PlaneFit plane;                                  // the frame: normal toward the outside
  Eigen::Matrix<double, 6, 1> quadric = Eigen::Matrix<double, 6, 1>::Zero();
  double robust_sigma = 0.0;                       // of the fitting points about the surface
  Eigen::Vector3d u = Eigen::Vector3d::UnitX(), w = Eigen::Vector3d::UnitY();  // in-plane axes

  // Signed distance of p above the surface, along the plane's normal.
  double height(const Eigen::Vector3d& p) const;
};

// Fits a plane, orients its normal along `outside` (any vector on the outside's side), then,
// for Quadric and at least 12 points, the quadric; falls back to the plane when the quadric
// is ill-conditioned (the points bunch on one side). Returns plane.valid == false when even
// the plane cannot be fitted.
ReferenceSurface fitReferenceSurface(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& outside,
                                     ReferenceKind kind);

// fitReferenceSurface, then refitted `rounds` times on the points nearest it: twice on the
// closest three quarters (trimmed least squares), then on all within trim_sigmas robust
// sigmas. A character line, an emblem's wall or another deformation caught in the ring would
// otherwise tilt or bend the reference. robust_sigma is that of the points of the last fit.
ReferenceSurface fitReferenceSurfaceTrimmed(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& outside,
                                            ReferenceKind kind, double trim_sigmas = 3.0, int rounds = 3);

}  // namespace dingdent::classification
