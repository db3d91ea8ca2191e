#include "dingdent/viz/snapshot.h"

#include <pcl/visualization/pcl_visualizer.h>
#include <vtkRenderWindow.h>

#include <cmath>

#include "dingdent/common/error.h"
#include "dingdent/viz/display.h"
#include "vtk_png.h"

namespace dingdent::viz {

struct SnapshotRenderer::Impl {
  std::unique_ptr<pcl::visualization::PCLVisualizer> viewer;
  InspectionScene scene;
  int width = 0, height = 0;
};

SnapshotRenderer::SnapshotRenderer() = default;
SnapshotRenderer::~SnapshotRenderer() = default;

std::string SnapshotRenderer::renderPng() {
  if (!run_) throw InputError("snapshot", "no run folder given");
  int index = -1;
  if (deformation_id_ != 0) {
    index = run_->findKept(deformation_id_);
    if (index < 0)
      throw InputError("--deformation", std::to_string(deformation_id_) + " is not a deformation of this run (it has " +
                                            std::to_string(run_->keptCount()) + ")");
  }
  if (!impl_) {
    requireDisplay("snapshot");
    auto impl = std::make_unique<Impl>();
    impl->viewer = std::make_unique<pcl::visualization::PCLVisualizer>("dingdent snapshot", false);
    vtkRenderWindow* window = impl->viewer->getRenderWindow();
    window->SetOffScreenRendering(1);
    impl->scene.setInputRun(run_);
    impl->scene.setFontScale(std::max(0.6, height_ / 800.0));
    impl->scene.setDeviationRange(deviation_range_);
    impl->scene.setDisplayTriangleLimit(display_limit_);
    impl->scene.addTo(*impl->viewer);
    impl_ = std::move(impl);
  }
  if (impl_->width != width_ || impl_->height != height_) {
    impl_->viewer->getRenderWindow()->SetSize(width_, height_);
    impl_->width = width_, impl_->height = height_;
  }
  const double aspect = static_cast<double>(width_) / height_;
  InspectionScene& scene = impl_->scene;
  if (scene.colouring() != colouring_ && !scene.setColouring(colouring_))
    throw InputError(run_->dir.string(), std::string("has no ") + colouringName(colouring_) + " to colour by" +
                                             (colouring_ == Colouring::Deviation ? " (its mesh.ply predates the deviation map: run it again)" : ""));
  if (index < 0) {
    camera_ = scene.overviewCamera(aspect);
    scene.setFocus(-1);
    scene.setVisible(Layer::ProfileLine, false);
    scene.setVisible(Layer::Rejected, true);
    scene.setLegendBoxVisible(true);
  } else {
    camera_ = scene.closeUpCamera(index, aspect);
    scene.setFocus(index);
    scene.setVisible(Layer::ProfileLine, true);
    scene.setLegendBoxVisible(false);
  }
  // Feature voxels are cells of s: drawn over s, left out of the other colourings.
  if (scene.hasLayer(Layer::FeatureVoxels)) scene.setVisible(Layer::FeatureVoxels, colouring_ == Colouring::S);
  InspectionScene::applyCamera(*impl_->viewer, camera_);
  scene.layoutOverlay(camera_, width_, height_);
  return detail::windowToPng(impl_->viewer->getRenderWindow());
}

const InspectionScene* SnapshotRenderer::scene() const { return impl_ ? &impl_->scene : nullptr; }

void SnapshotRenderer::render(const std::filesystem::path& png) { detail::writeBinaryFile(png, renderPng()); }

std::pair<int, int> parseImageSize(const std::string& text, const std::string& option) {
  const auto x = text.find_first_of("xX");
  auto bad = [&] { return InputError(option, "'" + text + "' is not WIDTHxHEIGHT in pixels (each 64..8192), e.g. 1600x1000"); };
  if (x == std::string::npos) throw bad();
  try {
    std::size_t used_w = 0, used_h = 0;
    const std::string ws = text.substr(0, x), hs = text.substr(x + 1);
    const int w = std::stoi(ws, &used_w), h = std::stoi(hs, &used_h);
    if (used_w != ws.size() || used_h != hs.size() || w < 64 || h < 64 || w > 8192 || h > 8192) throw bad();
    return {w, h};
  } catch (const InputError&) {
    throw;
  } catch (const std::exception&) {
    throw bad();
  }
}

}  // namespace dingdent::viz
