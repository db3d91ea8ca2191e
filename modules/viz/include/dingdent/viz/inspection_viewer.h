#pragma once
// `dingdent view RUN_DIR`: the inspection scene in an interactive PCLVisualizer window.
// Keys (viz/viewer_keys.h, also shown in the window, h hides them): n / b next / previous
// deformation (the camera flies to it), z back to the whole panel; 1 / 2 / 3 colour by s /
// deviation / segment, i raw input points; k, v, d, l, y, m layers on and off; t a snapshot
// to RUN_DIR/view-N.png; shift+click prints the point's position, s and deviation. PCL's own
// keys (q quit, r reset camera, +/- point size, ...) work too. A mesh over the display budget
// is drawn through a level of detail (viz/display_level.h).
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "dingdent/viz/run_folder.h"

namespace dingdent::viz {

class InspectionViewer {
public:
  void setInputRun(std::shared_ptr<const RunFolder> run) { run_ = std::move(run); }
  void setWindowSize(int width, int height) { width_ = width, height_ = height; }
  // InspectionScene::setDisplayTriangleLimit (default 3 M).
  void setDisplayTriangleLimit(std::size_t triangles) { display_limit_ = triangles; }
  // Opens the window and returns when it is closed. Throws InputError without a display.
  void spin();
  // For tests and demos: instead of waiting for a person, press these keys one after the
  // other (each camera flight finishes before the next), save the window to this PNG, close.
  void setScript(std::vector<std::string> keys, std::filesystem::path screenshot) {
    script_ = std::move(keys), screenshot_ = std::move(screenshot);
  }

private:
  std::shared_ptr<const RunFolder> run_;
  int width_ = 1500, height_ = 950;
  std::size_t display_limit_ = 3000000;
  std::vector<std::string> script_;
  std::filesystem::path screenshot_;
};

}  // namespace dingdent::viz
