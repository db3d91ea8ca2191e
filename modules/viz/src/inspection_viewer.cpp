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

#include "dingdent/common/error.h"
#include "dingdent/common/log.h"
#include "dingdent/viz/display.h"
#include "dingdent/viz/inspection_scene.h"
#include "vtk_png.h"

namespace dingdent::viz {
namespace {

const char* kHelp =
    "keys (h hides this)\n"
    "n / b   next / previous deformation\n"
    "z       whole panel\n"
    "m       surface coloured by s\n"
    "i       raw input cloud\n"
    "v       feature voxels\n"
    "d       deformations (kept)\n"
    "k       rejected segments\n"
    "l       profile line\n"
    "y       colour bar + legend\n"
    "r       reset camera\n"
    "q       quit";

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

}  // namespace

void InspectionViewer::spin() {
  if (!run_) throw InputError("view", "no run folder given");
  requireDisplay("view");
  pcl::visualization::PCLVisualizer viewer("dingdent view: " + run_->inputName());
  viewer.setSize(width_, height_);
  InspectionScene scene;
  scene.setInputRun(run_);
  scene.setLoadRawCloud(true);
  scene.setFontScale(height_ / 800.0);
  scene.addTo(viewer);
  if (!scene.rawCloudProblem().empty()) log::warn("raw cloud not shown: " + scene.rawCloudProblem());
  vtkRenderer* renderer = viewer.getRendererCollection()->GetFirstRenderer();

  auto help = vtkSmartPointer<vtkTextActor>::New();
  help->SetInput(kHelp);
  help->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
  help->GetPositionCoordinate()->SetValue(0.79, 0.985);
  help->GetTextProperty()->SetJustificationToLeft();
  help->GetTextProperty()->SetVerticalJustificationToTop();
  help->GetTextProperty()->SetFontFamilyToCourier();
  help->GetTextProperty()->SetFontSize(static_cast<int>(12 * height_ / 800.0));
  help->GetTextProperty()->SetColor(0.08, 0.08, 0.1);
  help->GetTextProperty()->SetBackgroundColor(1, 1, 1);
  help->GetTextProperty()->SetBackgroundOpacity(0.8);
  renderer->AddViewProp(help);
  auto status = vtkSmartPointer<vtkTextActor>::New();
  status->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
  status->GetPositionCoordinate()->SetValue(0.5, 0.012);
  status->GetTextProperty()->SetJustificationToCentered();
  status->GetTextProperty()->SetFontSize(static_cast<int>(15 * height_ / 800.0));
  status->GetTextProperty()->SetBold(true);
  status->GetTextProperty()->SetColor(0.05, 0.05, 0.1);
  status->GetTextProperty()->SetBackgroundColor(1, 1, 0.85);
  status->GetTextProperty()->SetBackgroundOpacity(0.85);
  renderer->AddViewProp(status);

  std::vector<int> kept;
  for (std::size_t i = 0; i < run_->deformations.size(); ++i)
    if (run_->deformations[i].kept) kept.push_back(static_cast<int>(i));
  int current = -1;  // index into kept; -1 = overview

  // Camera flights: from the current pose to the target over a few frames.
  CameraPose from, to;
  int frame = 0;
  constexpr int kFrames = 24;
  auto aspect = [&] {
    const int* size = viewer.getRenderWindow()->GetSize();
    return size[1] > 0 ? static_cast<double>(size[0]) / size[1] : 1.5;
  };
  auto flyTo = [&](const CameraPose& target) {
    from = currentPose(renderer->GetActiveCamera());
    to = target;
    frame = 1;
  };
  // One frame of the flight: eased interpolation from `from` to `to`.
  auto stepFlight = [&] {
    const double t = static_cast<double>(frame) / kFrames;
    const double s = t * t * (3.0 - 2.0 * t);
    CameraPose p;
    p.focal = (1 - s) * from.focal + s * to.focal;
    p.position = (1 - s) * from.position + s * to.position;
    p.up = ((1 - s) * from.up + s * to.up).normalized();
    p.view_angle_deg = (1 - s) * from.view_angle_deg + s * to.view_angle_deg;
    InspectionScene::applyCamera(viewer, p);
    frame = frame >= kFrames ? 0 : frame + 1;
  };
  auto say = [&](const std::string& text) { status->SetInput(text.c_str()); };
  auto describe = [&](int index) {
    const auto& d = run_->deformations[static_cast<std::size_t>(index)].d;
    char text[256];
    std::snprintf(text, sizeof text, "#%d %s  certainty %.3f  %.1f x %.1f mm  depth %.2f mm", d.id, report::toString(d.type),
                  d.certainty, d.width_mm, d.height_mm, d.depth_mm);
    return std::string(text);
  };
  auto toggle = [&](Layer layer) {
    if (!scene.hasLayer(layer)) {
      say(std::string(layerName(layer)) + ": not in this run" +
          (layer == Layer::RawCloud && !scene.rawCloudProblem().empty() ? " (" + scene.rawCloudProblem() + ")" : ""));
      return;
    }
    scene.setVisible(layer, !scene.visible(layer));
    say(std::string(layerName(layer)) + (scene.visible(layer) ? ": on" : ": off"));
  };
  auto focus = [&](int k) {
    current = k;
    if (current < 0) {
      scene.setFocus(-1);
      flyTo(scene.overviewCamera(aspect()));
      say("whole panel: " + std::to_string(kept.size()) + " deformations");
    } else {
      scene.setFocus(kept[static_cast<std::size_t>(current)]);
      scene.setVisible(Layer::ProfileLine, true);
      flyTo(scene.closeUpCamera(kept[static_cast<std::size_t>(current)], aspect()));
      say(describe(kept[static_cast<std::size_t>(current)]));
    }
  };

  viewer.registerKeyboardCallback([&](const pcl::visualization::KeyboardEvent& e) {
    if (!e.keyDown()) return;
    const std::string key = e.getKeySym();
    if (key == "n" || key == "b") {
      if (kept.empty()) {
        say("no deformations in this run");
        return;
      }
      const int n = static_cast<int>(kept.size());
      focus(key == "n" ? (current + 1) % n : (current <= 0 ? n - 1 : current - 1));
    } else if (key == "z") {
      focus(-1);
    } else if (key == "m") {
      toggle(Layer::Surface);
    } else if (key == "i") {
      if (!scene.hasLayer(Layer::RawCloud)) {
        toggle(Layer::RawCloud);
        return;
      }
      const bool raw = !scene.visible(Layer::RawCloud);
      scene.setVisible(Layer::RawCloud, raw);
      scene.setVisible(Layer::Surface, !raw);
      scene.setVisible(Layer::Rejected, !raw);
      say(raw ? "raw input cloud (i: back to the surface)" : "surface coloured by s");
    } else if (key == "v") {
      toggle(Layer::FeatureVoxels);
    } else if (key == "d") {
      toggle(Layer::Deformations);
    } else if (key == "k") {
      toggle(Layer::Rejected);
    } else if (key == "l") {
      toggle(Layer::ProfileLine);
    } else if (key == "y") {
      toggle(Layer::Legend);
    } else if (key == "h") {
      help->SetVisibility(!help->GetVisibility());
    }
  });

  InspectionScene::applyCamera(viewer, scene.overviewCamera(static_cast<double>(width_) / height_));
  say("n: next deformation   h: keys");
  if (!screenshot_.empty()) {
    vtkRenderWindowInteractor* interactor = viewer.getRenderWindow()->GetInteractor();
    viewer.spinOnce(1, true);
    for (const auto& key : script_) {
      interactor->SetKeyEventInformation(0, 0, key.size() == 1 ? key[0] : 0, 1, key.c_str());
      interactor->InvokeEvent(vtkCommand::KeyPressEvent);
      interactor->InvokeEvent(vtkCommand::KeyReleaseEvent);
      while (frame > 0) stepFlight();
    }
    detail::writeBinaryFile(screenshot_, detail::windowToPng(viewer.getRenderWindow()));
    return;
  }
  while (!viewer.wasStopped()) {
    viewer.spinOnce(frame > 0 ? 15 : 50, frame > 0);
    if (frame > 0) stepFlight();
  }
}

}  // namespace dingdent::viz
