#pragma once
// What a format reader hands to the validation step: the file's points as parsed, before any
// checking, scaling or dropping. Internal to the io module.
#include <Eigen/Core>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace dingdent::io::detail {

struct RawScan {
  std::string format;                         // "pcd", "ply", "obj", "stl", "xyz"
  std::vector<Eigen::Vector3f> points;        // in file units
  std::vector<Eigen::Vector3f> normals;       // empty, or one per point
  // Faces as read, not yet range-checked: face f has face_sizes[f] corners, stored one
  // after another in face_indices. Signed and wide so that a negative or huge index in the
  // file survives until it is checked.
  bool has_faces = false;
  std::vector<std::uint32_t> face_sizes;
  std::vector<std::int64_t> face_indices;
  bool organized = false;
  std::uint32_t width = 0, height = 0;        // the file's layout (height 1 when unorganised)
  std::optional<Eigen::Vector3f> viewpoint;   // in file units
  bool viewpoint_default = false;             // VIEWPOINT 0 0 0 1 0 0 0
};

}  // namespace dingdent::io::detail
