#pragma once
// The inspection scene of one run folder, built into a PCLVisualizer: the mesh coloured by s,
// by its deviation from the local reference or by segment, with a colour bar; the feature
// voxels; each kept deformation's box, mark and numbered label (placed beside it, never over
// another, with a leader line); the rejected segments drawn faintly and counted by reason in
// the legend; a scale bar and an up arrow; the raw input cloud.
// `dingdent view` shows it in a window, `dingdent snapshot` and report.html render it to PNG.
// Only forward declarations here: VTK and PCL's visualization headers stay in the .cpp.
#include <Eigen/Core>

#include <array>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "dingdent/viz/label_layout.h"
#include "dingdent/viz/run_folder.h"

namespace pcl::visualization {
class PCLVisualizer;
}
class vtkProp;

namespace dingdent::viz {

// What the surface is coloured by: s (the analysis's normal spread), the signed deviation from
// the local reference (mm, a diverging map, zero white), or the segment labels.
enum class Colouring { S, Deviation, Segments };
const char* colouringName(Colouring c);  // "s", "deviation", "segments"
Colouring parseColouring(const std::string& name);  // throws std::invalid_argument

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
  // The deviation map's symmetric range, mm (+-range); 0 (the default): from the deformations
  // found (the deepest kept one), else the 99th percentile of |deviation|.
  void setDeviationRange(double mm) { deviation_range_ = mm; }
  // Meshes with more triangles than this are shown through a display level of detail
  // (viz/display_level.h) built for the screen only; the analysis's numbers are the full mesh's.
  void setDisplayTriangleLimit(std::size_t triangles) { display_limit_ = triangles; }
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
  // Recolours the surface (and its colour bar); false when the run has nothing to colour by
  // (no "deviation" in an older mesh.ply, no segments), the colouring then unchanged.
  bool setColouring(Colouring colouring);
  Colouring colouring() const;
  bool hasColouring(Colouring colouring) const;
  double deviationRange() const;  // mm, after addTo
  std::size_t displayTriangles() const;  // triangles drawn (the level of detail's, when used)

  // Lays the 2D overlay out for an image of this size seen by this camera: the deformation
  // labels beside their marks (clear of each other, the title, legend and colour bar), their
  // leader lines, the scale bar. Snapshots call it before each render, the viewer on each frame.
  void layoutOverlay(const CameraPose& pose, int width, int height);
  // After layoutOverlay: the labels' boxes and the reserved ones (title, legend, colour bar,
  // scale bar), pixels from the top-left corner.
  const std::vector<PixelBox>& labelBoxes() const;
  std::vector<PixelBox> reservedBoxes() const;

  // The whole panel seen from the scanner's side, straight along its mean normal (turned toward
  // the viewpoint when the run knew it), fitted to its bounds so that it fills the image of
  // this aspect (width / height) but for the title strip and the right-hand column.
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
  double deviation_range_ = 0.0;
  std::size_t display_limit_ = 3000000;
  std::unique_ptr<Impl> impl_;
  std::string raw_problem_;
};

}  // namespace dingdent::viz
