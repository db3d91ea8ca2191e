#pragma once
// `dingdent view RUN_DIR`: the inspection scene in an interactive PCLVisualizer window.
// Keys (also shown in the window, h hides them):
//   n / b  next / previous deformation (the camera flies to it), z  whole panel
//   m  surface coloured by s      i  raw input cloud instead of the surface
//   v  feature voxels             d  kept deformations (boxes, marks, labels)
//   k  rejected segments          y  colour bar and legend      l  profile line
//   q  quit; PCL's own keys (r reset camera, j screenshot, +/- point size, ...) work too.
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
  std::vector<std::string> script_;
  std::filesystem::path screenshot_;
};

}  // namespace dingdent::viz
