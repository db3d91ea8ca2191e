#pragma once
// One deformation as handed to the marking robot (report.json "deformations"), or a
// segment that was rejected (report.json "rejected", with its reason).
#include <Eigen/Core>

#include <string>
#include <vector>

namespace dingdent::report {

enum class DeformationType { Ding, Dent };

inline const char* toString(DeformationType t) { return t == DeformationType::Ding ? "ding" : "dent"; }

struct Deformation {
  int id = 0;
  DeformationType type = DeformationType::Dent;
  double certainty = 0.5;          // 0..1
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  // mm: where the robot marks
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();   // the fitted plane's normal, toward the outside
  double area_mm2 = 0.0;
  double depth_mm = 0.0;
  double width_mm = 0.0;
  double height_mm = 0.0;
  Eigen::Vector3d bbox_min = Eigen::Vector3d::Zero();
  Eigen::Vector3d bbox_max = Eigen::Vector3d::Zero();
  std::string reason;              // why it was rejected; empty for kept ones
};

using DeformationList = std::vector<Deformation>;

}  // namespace dingdent::report
