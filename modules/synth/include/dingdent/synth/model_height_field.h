#pragma once
// A panel's base shape read from a real car model: one part's outermost surface seen along
// the panel's outside direction, rasterized into a fine height grid over a crop rectangle.
// The model's coarse triangles are made smooth first: each is Phong-tessellated with its
// vertex normals (Boubekeur & Alexa 2008, shape factor 3/4) and subdivided to the grid's
// spacing, the outermost hit kept per grid node (overhangs: the outermost layer), then the
// grid gets a light Gaussian (facet edges and the model's vertex quantization would otherwise
// look like features). PanelSurface reads it with C1 (Catmull-Rom) interpolation.
#include <Eigen/Core>

#include <memory>
#include <string>
#include <vector>

#include "dingdent/synth/npz_model.h"

namespace dingdent::synth {

// Which part, seen from where, cropped how (all in the model's frame, mm).
struct ModelView {
  std::string file;                        // as written in the spec (resolved by resolveDataFile)
  std::string part = "body";               // every part of that name
  Eigen::Vector3d outside{0.0, -1.0, 0.0};  // the panel's +z: from the surface toward the scanner
  Eigen::Vector3d up{0.0, 0.0, 1.0};        // the panel's +y (projected across `outside`)
  Eigen::Vector3d center_mm = Eigen::Vector3d::Zero();  // the crop's centre (its along-outside part is ignored)
  Eigen::Vector2d size_mm{400.0, 300.0};   // the crop rectangle (panel x, panel y)
  double grid_mm = 0.5;                    // height grid spacing
  double smoothing_mm = 1.5;               // Gaussian sigma on the grid (0: none)
};

// What rasterizing found, for the log and the tests.
struct ModelHeightStats {
  std::size_t triangles = 0;        // of the part, in the crop
  double coverage = 0.0;            // share of the crop's grid nodes with surface under them
  double max_slope_deg = 0.0;       // steepest surface in the crop (after smoothing)
  std::size_t jumps = 0;            // neighbouring nodes more than 5 mm apart in height (layer changes)
};

class ModelHeightField {
public:
  using Ptr = std::shared_ptr<ModelHeightField>;
  using ConstPtr = std::shared_ptr<const ModelHeightField>;

  // Throws InputError(file, problem) for a missing part, a crop off the part, a bad frame.
  ModelHeightField(const TriangleModel& model, const ModelView& view);

  // Panel frame: x = up x outside, y = up (made orthogonal to outside), z = outside, origin on
  // the surface above the crop centre (so height(0, 0) = 0).
  double height(const Eigen::Vector2d& xy) const;
  bool covered(const Eigen::Vector2d& xy) const;        // surface under this point
  double coverageDistance(const Eigen::Vector2d& xy) const;  // to the nearest uncovered node (large when none)
  // Off the surface: a lower bound of the distance to the nearest surface (0 on it), so that a
  // ray crossing a gap of the model can stride across it.
  double uncoveredDistance(const Eigen::Vector2d& xy) const;

  const ModelView& view() const { return view_; }
  const ModelHeightStats& stats() const { return stats_; }
  // Model frame -> panel frame: p_panel = rotation (p_model - origin).
  const Eigen::Matrix3d& rotation() const { return rotation_; }
  const Eigen::Vector3d& origin() const { return origin_; }

  // The raw grid (row-major, x fastest), for tests.
  int nx() const { return nx_; }
  int ny() const { return ny_; }
  Eigen::Vector2d nodePosition(int i, int j) const { return corner_ + Eigen::Vector2d(i, j) * view_.grid_mm; }
  double nodeHeight(int i, int j) const { return z_[index(i, j)]; }
  bool nodeCovered(int i, int j) const { return covered_[index(i, j)] != 0; }

private:
  std::size_t index(int i, int j) const { return static_cast<std::size_t>(j) * nx_ + i; }
  double at(int i, int j) const;  // clamped to the grid

  ModelView view_;
  ModelHeightStats stats_;
  Eigen::Matrix3d rotation_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  Eigen::Vector2d corner_ = Eigen::Vector2d::Zero();  // panel xy of node (0, 0)
  int nx_ = 0, ny_ = 0;
  std::vector<float> z_;
  std::vector<std::uint8_t> covered_;
  std::vector<float> distance_;  // to the nearest uncovered node, mm (capped)
  std::vector<float> gap_;       // from an uncovered node to the nearest covered one, mm (chamfer)
};

// Reads (and caches, by resolved path) the model file and builds the field. Throws
// InputError("<resolved path>", problem).
ModelHeightField::ConstPtr loadModelHeightField(const ModelView& view);

}  // namespace dingdent::synth
