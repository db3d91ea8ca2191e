#pragma once
// InspectionScene's state and its layer builder (internal to modules/viz): inspection_scene.cpp
// shows and hides the layers and places the cameras, inspection_layers.cpp builds the layers.
#include <pcl/visualization/pcl_visualizer.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkProp.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkTextActor.h>
#include <Eigen/Core>

#include <map>
#include <string>
#include <vector>

#include "dingdent/viz/inspection_scene.h"

namespace dingdent::viz {

struct InspectionScene::Impl {
  std::map<Layer, std::vector<vtkSmartPointer<vtkProp>>> props;
  std::map<Layer, bool> shown;
  std::vector<vtkSmartPointer<vtkProp>> profile_lines;  // one per deformation index (null when none)
  int focus = -1;
  vtkSmartPointer<vtkTextActor> title;
  std::vector<vtkSmartPointer<vtkProp>> legend_box;
  std::string overview_title;
  // The panel's frame.
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d major = Eigen::Vector3d::UnitX();
  Eigen::Vector3d up = Eigen::Vector3d::UnitY();
  std::vector<Eigen::Vector3d> extent_points;  // a subsample of the surface, for framing
};

// addTo's state and one member function per layer, called in the order the layers are drawn.
class InspectionScene::Builder {
public:
  Builder(InspectionScene& scene, pcl::visualization::PCLVisualizer& viewer)
      : scene_(scene), impl_(*scene.impl_), run_(*scene.run_), viewer_(viewer),
        renderer_(viewer.getRendererCollection()->GetFirstRenderer()), shapes_(*viewer.getShapeActorMap()),
        base_font_(static_cast<int>(std::lround(15 * scene.font_scale_))) {}

  void setUp();
  void frame();
  void surface();
  void deformations();
  void colourBar();
  void legend();
  void title();
  void rawCloud();

private:
  void addLabel(Layer layer, vtkSmartPointer<vtkProp> prop) {
    overlay_->AddViewProp(prop);
    impl_.props[layer].push_back(prop);
  }
  void add(Layer layer, vtkSmartPointer<vtkProp> prop) {
    renderer_->AddViewProp(prop);
    if (auto* a = vtkActor::SafeDownCast(prop)) shapes_["dingdent_" + std::to_string(serial_++)] = a;
    impl_.props[layer].push_back(prop);
  }
  void rejectedSegments(const vtkSmartPointer<vtkPoints>& points, const vtkSmartPointer<vtkPolyData>& poly);
  void featureVoxels();

  InspectionScene& scene_;
  Impl& impl_;
  const RunFolder& run_;
  pcl::visualization::PCLVisualizer& viewer_;
  vtkRenderer* renderer_;
  pcl::visualization::ShapeActorMap& shapes_;
  vtkSmartPointer<vtkRenderer> overlay_;
  int serial_ = 0;
  const int base_font_;
  double size_ref_ = 1.0;
  double threshold_ = 0.0, s_top_ = 0.0;
};

}  // namespace dingdent::viz
