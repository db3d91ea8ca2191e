#include "dingdent/viz/inspection_viewer.h"

#include <pcl/visualization/pcl_visualizer.h>
#include <vtkCallbackCommand.h>
#include <vtkCamera.h>
#include <vtkRenderWindowInteractor.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkRendererCollection.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>

#include <cmath>
#include <filesystem>
#include <iostream>

#include "dingdent/common/error.h"
#include "dingdent/common/format.h"
#include "dingdent/common/log.h"
#include "dingdent/viz/display.h"
#include "dingdent/viz/inspection_scene.h"
#include "dingdent/viz/point_probe.h"
#include "dingdent/viz/viewer_keys.h"
#include "vtk_png.h"

namespace dingdent::viz {
namespace {

CameraPose currentPose(vtkCamera* cam) {
  CameraPose p;
  double v[3];
  cam->GetPosition(v);
  p.position = {v[0], v[1], v[2]};
  cam->GetFocalPoint(v);
  p.focal = {v[0], v[1], v[2]};
  cam->GetViewUp(v);
  p.up = {v[0], v[1], v[2]};
  p.view_angle_deg = cam->GetViewAngle();
  return p;
}

// The key help, in the top-right corner (h hides it); fonts scale with the window's height.
vtkSmartPointer<vtkTextActor> helpOverlay(int height) {
  auto help = vtkSmartPointer<vtkTextActor>::New();
  help->SetInput(viewerHelp().c_str());
  help->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
  help->GetPositionCoordinate()->SetValue(0.01, 0.88);
  help->GetTextProperty()->SetJustificationToLeft();
  help->GetTextProperty()->SetVerticalJustificationToTop();
  help->GetTextProperty()->SetFontFamilyToCourier();
  help->GetTextProperty()->SetFontSize(static_cast<int>(12 * height / 800.0));
  help->GetTextProperty()->SetColor(0.08, 0.08, 0.1);
  help->GetTextProperty()->SetBackgroundColor(1, 1, 1);
  help->GetTextProperty()->SetBackgroundOpacity(0.8);
  return help;
}

// The status line at the bottom: what the last key did.
vtkSmartPointer<vtkTextActor> statusLine(int height) {
  auto status = vtkSmartPointer<vtkTextActor>::New();
  status->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
  status->GetPositionCoordinate()->SetValue(0.5, 0.012);
  status->GetTextProperty()->SetJustificationToCentered();
  status->GetTextProperty()->SetFontSize(static_cast<int>(15 * height / 800.0));
  status->GetTextProperty()->SetBold(true);
  status->GetTextProperty()->SetColor(0.05, 0.05, 0.1);
  status->GetTextProperty()->SetBackgroundColor(1, 1, 0.85);
  status->GetTextProperty()->SetBackgroundOpacity(0.85);
  return status;
}

// Camera flights: from the current pose to the target over a few frames, so that the eye
// follows where a key moved the view.
struct CameraFlight {
  static constexpr int kFrames = 24;
  CameraPose from, to;
  int frame = 0;  // the next frame to show; 0: not flying

  void start(vtkCamera* camera, const CameraPose& target) {
    from = currentPose(camera);
    to = target;
    frame = 1;
  }
  // One frame of the flight: eased interpolation from `from` to `to`.
  void step(pcl::visualization::PCLVisualizer& viewer) {
    const double t = static_cast<double>(frame) / kFrames;
    const double s = t * t * (3.0 - 2.0 * t);
    CameraPose p;
    p.focal = (1 - s) * from.focal + s * to.focal;
    p.position = (1 - s) * from.position + s * to.position;
    p.up = ((1 - s) * from.up + s * to.up).normalized();
    p.view_angle_deg = (1 - s) * from.view_angle_deg + s * to.view_angle_deg;
    InspectionScene::applyCamera(viewer, p);
    frame = frame >= kFrames ? 0 : frame + 1;
  }
};

// What the keys do: step through the kept deformations (the camera flies to each) and
// switch the scene's layers, saying so in the status line.
class KeyControls {
public:
  KeyControls(pcl::visualization::PCLVisualizer& viewer, InspectionScene& scene, const RunFolder& run,
              vtkTextActor* status, vtkTextActor* help, CameraFlight& flight)
      : viewer_(viewer), scene_(scene), run_(run), status_(status), help_(help), flight_(flight) {
    for (std::size_t i = 0; i < run.deformations.size(); ++i)
      if (run.deformations[i].kept) kept_.push_back(static_cast<int>(i));
  }

  void say(const std::string& text) { status_->SetInput(text.c_str()); }

  void press(const std::string& key) {
    const ViewerAction action = viewerAction(key);
    switch (action) {
      case ViewerAction::NextDeformation:
      case ViewerAction::PreviousDeformation: {
        if (kept_.empty()) {
          say("no deformations in this run");
          return;
        }
        const int n = static_cast<int>(kept_.size());
        focus(action == ViewerAction::NextDeformation ? (current_ + 1) % n : (current_ <= 0 ? n - 1 : current_ - 1));
        break;
      }
      case ViewerAction::Overview: focus(-1); break;
      case ViewerAction::ColourS: colour(Colouring::S); break;
      case ViewerAction::ColourDeviation: colour(Colouring::Deviation); break;
      case ViewerAction::ColourSegments: colour(Colouring::Segments); break;
      case ViewerAction::RawPoints: toggleRawCloud(); break;
      case ViewerAction::ToggleRejected: toggle(Layer::Rejected); break;
      case ViewerAction::ToggleFeatureVoxels: toggle(Layer::FeatureVoxels); break;
      case ViewerAction::ToggleDeformations: toggle(Layer::Deformations); break;
      case ViewerAction::ToggleProfileLine: toggle(Layer::ProfileLine); break;
      case ViewerAction::ToggleLegend: toggle(Layer::Legend); break;
      case ViewerAction::ToggleSurface: toggle(Layer::Surface); break;
      case ViewerAction::Snapshot: snapshot(); break;
      case ViewerAction::ToggleHelp: help_->SetVisibility(!help_->GetVisibility()); break;
      case ViewerAction::None: break;
    }
  }

private:
  double aspect() const {
    const int* size = viewer_.getRenderWindow()->GetSize();
    return size[1] > 0 ? static_cast<double>(size[0]) / size[1] : 1.5;
  }
  std::string describe(int index) const {
    const auto& d = run_.deformations[static_cast<std::size_t>(index)].d;
    char text[256];
    std::snprintf(text, sizeof text, "#%d %s  certainty %.3f  %.1f x %.1f mm  depth %.2f mm", d.id, report::toString(d.type),
                  d.certainty, d.width_mm, d.height_mm, d.depth_mm);
    return std::string(text);
  }
  void toggle(Layer layer) {
    if (!scene_.hasLayer(layer)) {
      say(std::string(layerName(layer)) + ": not in this run" +
          (layer == Layer::RawCloud && !scene_.rawCloudProblem().empty() ? " (" + scene_.rawCloudProblem() + ")" : ""));
      return;
    }
    scene_.setVisible(layer, !scene_.visible(layer));
    say(std::string(layerName(layer)) + (scene_.visible(layer) ? ": on" : ": off"));
  }
  // The raw cloud replaces the surface and the rejected segments, and back.
  void toggleRawCloud() {
    if (!scene_.hasLayer(Layer::RawCloud)) {
      toggle(Layer::RawCloud);
      return;
    }
    const bool raw = !scene_.visible(Layer::RawCloud);
    scene_.setVisible(Layer::RawCloud, raw);
    scene_.setVisible(Layer::Surface, !raw);
    scene_.setVisible(Layer::Rejected, !raw);
    say(raw ? "raw input cloud (i: back to the surface)" : "surface coloured by s");
  }
  void colour(Colouring c) {
    if (scene_.visible(Layer::RawCloud)) toggleRawCloud();
    if (!scene_.setColouring(c)) {
      say(std::string("no ") + colouringName(c) + " in this run" +
          (c == Colouring::Deviation ? " (its mesh.ply predates the deviation map: run it again)" : ""));
      return;
    }
    say(c == Colouring::S          ? std::string("colour: s")
        : c == Colouring::Segments ? std::string("colour: segments (kept: their type's colour, rejected: grey)")
                                   : "colour: deviation from the local reference, +-" + fixed(scene_.deviationRange(), 2) + " mm");
  }
  // The window as it is, to RUN_DIR/view-N.png (the first N not taken).
  void snapshot() {
    std::filesystem::path png;
    for (int k = 1; png.empty() || std::filesystem::exists(png); ++k) png = run_.dir / ("view-" + std::to_string(k) + ".png");
    try {
      detail::writeBinaryFile(png, detail::windowToPng(viewer_.getRenderWindow()));
      say("snapshot: " + png.string());
      std::cout << "snapshot: " << png.string() << std::endl;
    } catch (const std::exception& e) {
      say(std::string("snapshot failed: ") + e.what());
    }
  }
  // k: index into the kept deformations; -1: the whole panel.
  void focus(int k) {
    vtkRenderer* renderer = viewer_.getRendererCollection()->GetFirstRenderer();
    current_ = k;
    if (current_ < 0) {
      scene_.setFocus(-1);
      flight_.start(renderer->GetActiveCamera(), scene_.overviewCamera(aspect()));
      say("whole panel: " + std::to_string(kept_.size()) + " deformations");
    } else {
      scene_.setFocus(kept_[static_cast<std::size_t>(current_)]);
      scene_.setVisible(Layer::ProfileLine, true);
      flight_.start(renderer->GetActiveCamera(), scene_.closeUpCamera(kept_[static_cast<std::size_t>(current_)], aspect()));
      say(describe(kept_[static_cast<std::size_t>(current_)]));
    }
  }

  pcl::visualization::PCLVisualizer& viewer_;
  InspectionScene& scene_;
  const RunFolder& run_;
  vtkTextActor* status_;
  vtkTextActor* help_;
  CameraFlight& flight_;
  std::vector<int> kept_;
  int current_ = -1;  // index into kept_; -1 = overview
};

}  // namespace

void InspectionViewer::spin() {
  if (!run_) throw InputError("view", "no run folder given");
  requireDisplay("view");
  pcl::visualization::PCLVisualizer viewer("dingdent view: " + run_->inputName());
  viewer.setSize(width_, height_);
  InspectionScene scene;
  scene.setInputRun(run_);
  scene.setLoadRawCloud(true);
  scene.setDisplayTriangleLimit(display_limit_);
  scene.setFontScale(height_ / 800.0);
  scene.addTo(viewer);
  if (!scene.rawCloudProblem().empty()) log::warn("raw cloud not shown: " + scene.rawCloudProblem());
  vtkRenderer* renderer = viewer.getRendererCollection()->GetFirstRenderer();
  const auto help = helpOverlay(height_);
  renderer->AddViewProp(help);
  const auto status = statusLine(height_);
  renderer->AddViewProp(status);

  CameraFlight flight;
  KeyControls controls(viewer, scene, *run_, status, help, flight);
  viewer.registerKeyboardCallback([&](const pcl::visualization::KeyboardEvent& e) {
    if (e.keyDown()) controls.press(e.getKeySym());
  });

  viewer.registerPointPickingCallback([&](const pcl::visualization::PointPickingEvent& e) {
    float x, y, z;
    e.getPoint(x, y, z);
    const std::string text = probePoint(*run_, Eigen::Vector3f(x, y, z));
    std::cout << text << std::endl;
    controls.say(text);
  });
  // The labels, leader lines and scale bar follow the camera: laid out before every frame.
  struct LayoutTarget {
    InspectionScene* scene;
    vtkRenderer* renderer;
  } target{&scene, renderer};
  auto layout = vtkSmartPointer<vtkCallbackCommand>::New();
  layout->SetClientData(&target);
  layout->SetCallback([](vtkObject*, unsigned long, void* data, void*) {
    auto* t = static_cast<LayoutTarget*>(data);
    const int* size = t->renderer->GetRenderWindow()->GetSize();
    t->scene->layoutOverlay(currentPose(t->renderer->GetActiveCamera()), size[0], size[1]);
  });
  renderer->AddObserver(vtkCommand::StartEvent, layout);

  InspectionScene::applyCamera(viewer, scene.overviewCamera(static_cast<double>(width_) / height_));
  controls.say("n: next deformation   1/2/3: colour by s/deviation/segment   h: keys");

  if (!screenshot_.empty()) {
    // Scripted: each key's flight to its end, then the window to the PNG.
    vtkRenderWindowInteractor* interactor = viewer.getRenderWindow()->GetInteractor();
    viewer.spinOnce(1, true);
    for (const auto& key : script_) {
      interactor->SetKeyEventInformation(0, 0, key.size() == 1 ? key[0] : 0, 1, key.c_str());
      interactor->InvokeEvent(vtkCommand::KeyPressEvent);
      interactor->InvokeEvent(vtkCommand::KeyReleaseEvent);
      while (flight.frame > 0) flight.step(viewer);
    }
    detail::writeBinaryFile(screenshot_, detail::windowToPng(viewer.getRenderWindow()));
    return;
  }
  while (!viewer.wasStopped()) {
    viewer.spinOnce(flight.frame > 0 ? 15 : 50, flight.frame > 0);
    if (flight.frame > 0) flight.step(viewer);
  }
}

}  // namespace dingdent::viz
