#pragma once
// The detections of a dingdent report.json (schema "dingdent.report/1"), the part the
// evaluator needs: each deformation's id, type, certainty and centroid.
#include <Eigen/Core>

#include <string>
#include <vector>

namespace dingdent::evaluation {

struct Detection {
  long long id = 0;
  std::string type;  // "ding" or "dent"
  double certainty = 0.0;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  double depth_mm = 0.0;
  double width_mm = 0.0;
  double height_mm = 0.0;
};

struct DetectionReport {
  std::string schema;
  std::string input;
  std::vector<Detection> detections;  // may be empty: nothing found
};

// Throws dingdent::InputError("<path>", ...) when the file is missing, empty, not JSON,
// has another schema, or lacks "deformations" / a deformation's type or centroid.
DetectionReport readDetectionReport(const std::string& path);

}  // namespace dingdent::evaluation
