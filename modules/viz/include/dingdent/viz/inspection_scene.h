#pragma once
// The inspection scene of one run folder, built into a PCLVisualizer: the mesh coloured by s
// with a colour bar, the feature voxels, each kept deformation's box, mark and label (type,
// certainty), the rejected segments muted with their reason, the raw input cloud, a legend.
// `dingdent view` shows it in a window, `dingdent snapshot` and report.html render it to PNG.
// Only forward declarations here: VTK and PCL's visualization headers stay in the .cpp.
#include <Eigen/Core>

#include <array>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "dingdent/viz/run_folder.h"

namespace pcl::visualization {
class PCLVisualizer;
}
class vtkProp;

namespace dingdent::viz {

enum class Layer { Surface, FeatureVoxels, Deformations, Rejected, RawCloud, Legend, Title, ProfileLine };
const char* layerName(Layer layer);

struct CameraPose {
  Eigen::Vector3d position = Eigen::Vector3d(0, 0, 1);
  Eigen::Vector3d focal = Eigen::Vector3d::Zero();
  Eigen::Vector3d up = Eigen::Vector3d::UnitY();
  double view_angle_deg = 30.0;
};

class InspectionScene {
public:
  using Ptr = std::shared_ptr<InspectionScene>;

  InspectionScene();
  ~InspectionScene();

  void setInputRun(std::shared_ptr<const RunFolder> run) { run_ = std::move(run); }
  // Text sizes are multiplied by this (1: a ~800 pixel high image).
  void setFontScale(double scale) { font_scale_ = scale; }
  // Read the raw input scan for the RawCloud layer (the interactive viewer does; snapshots
  // do not need it).
  void setLoadRawCloud(bool load) { load_raw_ = load; }
  // Builds every layer into the viewer (the raw cloud is read from the input scan when it
  // can be found). Call once.
  void addTo(pcl::visualization::PCLVisualizer& viewer);

  void setVisible(Layer layer, bool visible);
  bool visible(Layer layer) const;
  bool hasLayer(Layer layer) const;
  // In a close-up: only that deformation's profile line is shown; -1: none.
  void setFocus(int deformation_index);
  // The legend box (not the colour bar) on or off while the Legend layer is on: close-ups
  // leave it out.
  void setLegendBoxVisible(bool visible);

  // Whole panel seen from the outside, slightly oblique, filling an image of this aspect
  // (width / height).
  CameraPose overviewCamera(double aspect) const;
  // Close on deformations[index] (an index into RunFolder::deformations).
  CameraPose closeUpCamera(int index, double aspect) const;
  static void applyCamera(pcl::visualization::PCLVisualizer& viewer, const CameraPose& pose);

  // Where a 3D point lands in an image of this size seen by this camera: pixel column and row
  // counted from the top-left, and whether it is in front of the camera.
  static Eigen::Vector2d project(const CameraPose& pose, int width, int height, const Eigen::Vector3d& point,
                                 bool* in_front = nullptr);

  const RunFolder& run() const { return *run_; }
  std::string rawCloudProblem() const { return raw_problem_; }

private:
  struct Impl;
  class Builder;  // addTo's layers, one builder each (inspection_scene.cpp)
  std::shared_ptr<const RunFolder> run_;
  double font_scale_ = 1.0;
  bool load_raw_ = false;
  std::unique_ptr<Impl> impl_;
  std::string raw_problem_;
};

}  // namespace dingdent::viz
