#pragma once
// InspectionScene's state and its layer builder (internal to modules/viz): inspection_scene.cpp
// shows and hides the layers and places the cameras, inspection_layers.cpp builds the layers.
#include <pcl/visualization/pcl_visualizer.h>
#include <vtkActor2D.h>
#include <vtkPoints.h>
#include <vtkPolyDataMapper.h>
#include <vtkScalarBarActor.h>
#include <vtkPolyData.h>
#include <vtkProp.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkTextActor.h>
#include <Eigen/Core>

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "dingdent/viz/inspection_scene.h"
#include "dingdent/viz/label_layout.h"

namespace dingdent::viz {

// The overview's layout, as shares of the image: the panel is fitted into the part left of
// kColumnX (below the title); the legend sits at the column's top, the colour bar (normalized
// viewport, from the bottom-left) at its bottom.
inline constexpr double kColumnX = 0.80;
inline constexpr double kBarX = 0.835, kBarY = 0.04, kBarW = 0.15, kBarH = 0.44;
inline constexpr std::size_t kLegendReasons = 7;  // reason lines; the legend stays within ~10

struct InspectionScene::Impl {
  std::map<Layer, std::vector<vtkSmartPointer<vtkProp>>> props;
  std::map<Layer, bool> shown;
  std::vector<vtkSmartPointer<vtkProp>> profile_lines;  // one per deformation index (null when none)
  int focus = -1;
  vtkSmartPointer<vtkTextActor> title;
  std::vector<vtkSmartPointer<vtkProp>> legend_box;
  std::string overview_title;
  Eigen::Vector2d title_size = Eigen::Vector2d::Zero();  // pixels
  // The panel's frame.
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d major = Eigen::Vector3d::UnitX();
  Eigen::Vector3d up = Eigen::Vector3d::UnitY();
  std::vector<Eigen::Vector3d> extent_points;  // a subsample of the surface, for framing
  std::optional<Eigen::Vector3d> viewpoint;    // report.json's, when the run knew it

  // The surface and its colourings (surface_colouring.cpp).
  vtkSmartPointer<vtkPolyData> surface;
  vtkSmartPointer<vtkPolyDataMapper> surface_mapper;
  vtkSmartPointer<vtkScalarBarActor> bar;
  Colouring colouring = Colouring::S;
  double s_top = 1.0, deviation_range = 0.0;  // the colour bars' ranges (deviation: +-)
  std::string s_bar_title = "s";
  std::size_t display_triangles = 0;

  // The 2D overlay laid out per image (overview_overlay.cpp): a label per kept deformation
  // beside its mark, leader lines, the legend box in the top-right corner, scale bar, up arrow.
  struct MarkerLabel {
    int index = 0;  // into RunFolder::deformations
    Eigen::Vector3d at;
    vtkSmartPointer<vtkTextActor> text;
    double width = 0, height = 0;  // pixels
  };
  std::vector<MarkerLabel> labels;
  std::vector<PixelBox> label_boxes;  // where the last layout put them (top-left origin)
  vtkSmartPointer<vtkPolyData> leaders, scale_bar, up_arrow;
  vtkSmartPointer<vtkTextActor> scale_text, up_text;
  struct LegendPiece {
    vtkSmartPointer<vtkProp> prop;
    double x = 0, y = 0;  // from the legend box's bottom-left corner
    bool text = false;
  };
  std::vector<LegendPiece> legend_pieces;
  double legend_w = 0, legend_h = 0;
  PixelBox legend_px, title_px, bar_px, scale_px;  // reserved, top-left origin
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
  void markerLabels();
  void scaleAndUp();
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
  void rejectedSegments(const geometry::TriangleMesh& drawn, const std::vector<float>& segment,
                        const vtkSmartPointer<vtkPoints>& points, const vtkSmartPointer<vtkPolyData>& poly);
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
