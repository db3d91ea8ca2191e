#pragma once
// Reading scans: .pcd, .ply (points, or a mesh with faces), .obj, .stl (ASCII and binary),
// .xyz/.txt (x y z [nx ny nz] per line). PCL's readers do the parsing where they work; what
// they return is validated here: non-finite points are dropped and counted, face indices
// are range-checked, an empty result is an error. Every problem is a dingdent::InputError
// naming the file; a truncated or garbage file never crashes.
#include <Eigen/Core>

#include <cstdint>
#include <optional>
#include <string>

#include "dingdent/geometry/cloud_fwd.h"
#include "dingdent/geometry/triangle_mesh.h"

namespace dingdent::io {

struct ScanReadOptions {
  double unit_scale = 1.0;  // multiply coordinates by this (1000 for a file in metres)
};

struct Scan {
  std::string path;
  std::string format;            // "pcd", "ply", "obj", "stl", "xyz"
  CloudPtr cloud;                // always set: the points (for a mesh, its vertices)
  // The file carried normals (for a mesh: vertex normals). Normals are all or nothing: when at
  // most 1 in 100 points has an unusable normal (non-finite or zero), a mesh vertex among them
  // gets the area-weighted normal of its faces and any other is dropped (counted in
  // dropped_nonfinite); when more do, has_normals is false and the cloud's normals are zero.
  bool has_normals = false;
  geometry::TriangleMesh::Ptr mesh;  // set when the file had faces
  std::optional<Eigen::Vector3f> viewpoint;  // a PCD file's VIEWPOINT line, scaled to mm
  // The VIEWPOINT line was 0 0 0 1 0 0 0: what PCL's writers put there when they know no
  // sensor, so a sensor origin only where the grid is a sensor's own (organised).
  bool viewpoint_default = false;
  std::size_t dropped_nonfinite = 0;  // points with NaN/inf coordinates (or normals) removed
  // Faces of the file that used a dropped point or had fewer than 3 corners, plus triangles
  // (after fan triangulation of larger polygons) with a repeated vertex.
  std::size_t dropped_faces = 0;
  bool organized = false;             // the file was an organised (width x height) cloud
  // The file's layout before dropping: width x height for an organised PCD, points x 1
  // otherwise. `cloud` itself is always unorganised (height 1, only finite points).
  std::uint32_t source_width = 0;
  std::uint32_t source_height = 0;
};

// Throws dingdent::InputError("<path>", "<problem>") (for text formats "<path>:<line>").
// A coordinate beyond 1e15 in magnitude rejects the file ("coordinates out of range").
Scan readScan(const std::string& path, const ScanReadOptions& options = {});

// The lower-case extensions readScan accepts, for messages: ".pcd, .ply, .obj, .stl, .xyz, .txt".
std::string supportedScanExtensions();

}  // namespace dingdent::io
