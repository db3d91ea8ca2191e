#pragma once
// The inspection scene rendered off screen to PNG: the whole panel, or close on one
// deformation (with its height profile line drawn across it). Needs an X display (a real one
// or Xvfb: `xvfb-run -a dingdent snapshot ...`); without one, render() throws InputError
// instead of letting VTK abort.
#include <filesystem>
#include <memory>
#include <string>

#include "dingdent/viz/inspection_scene.h"
#include "dingdent/viz/run_folder.h"

namespace dingdent::viz {

class SnapshotRenderer {
public:
  SnapshotRenderer();
  ~SnapshotRenderer();

  void setInputRun(std::shared_ptr<const RunFolder> run) { run_ = std::move(run); }
  void setSize(int width, int height) { width_ = width, height_ = height; }
  // The report id of a kept deformation to close in on; 0 (the default): the whole panel.
  void setDeformation(int id) { deformation_id_ = id; }
  // What the surface is coloured by (default s); a run without it (no "deviation" in an older
  // mesh.ply) makes renderPng throw InputError.
  void setColouring(Colouring colouring) { colouring_ = colouring; }
  // The deviation map's +- range in mm; 0: automatic (InspectionScene::setDeviationRange).
  void setDeviationRange(double mm) { deviation_range_ = mm; }
  // InspectionScene::setDisplayTriangleLimit; set before the first render.
  void setDisplayTriangleLimit(std::size_t triangles) { display_limit_ = triangles; }

  // PNG file bytes. The scene is built on the first call and reused by later ones (with
  // another deformation, say). Throws InputError: no display, unknown deformation id.
  std::string renderPng();
  void render(const std::filesystem::path& png);

  // The camera of the last render, for finding where things landed in the image.
  const CameraPose& camera() const { return camera_; }
  // The scene of the last render (its label boxes, colouring), null before the first.
  const InspectionScene* scene() const;
  int width() const { return width_; }
  int height() const { return height_; }

private:
  struct Impl;
  std::shared_ptr<const RunFolder> run_;
  int width_ = 1600, height_ = 1000;
  int deformation_id_ = 0;
  Colouring colouring_ = Colouring::S;
  double deviation_range_ = 0.0;
  std::size_t display_limit_ = 3000000;
  CameraPose camera_;
  std::unique_ptr<Impl> impl_;
};

// "1600x1000" -> {1600, 1000}; throws InputError(option, ...) for anything else (each side
// 64..8192).
std::pair<int, int> parseImageSize(const std::string& text, const std::string& option);

}  // namespace dingdent::viz
