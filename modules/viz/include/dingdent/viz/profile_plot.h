#pragma once
// One deformation's height profile (height_profile.h) as a PNG line chart: height above its
// reference plane along its width direction, the plane at 0, the reported depth marked.
#include <filesystem>
#include <string>

#include "dingdent/report/deformation.h"
#include "dingdent/viz/height_profile.h"

namespace dingdent::viz {

class ProfilePlot {
public:
  void setProfile(const HeightProfileResult& profile) { profile_ = profile; }
  void setDeformation(const report::Deformation& d) { deformation_ = d; }
  void setSize(int width, int height) { width_ = width, height_ = height; }

  std::string renderPng() const;  // PNG file bytes; InputError without a display
  void render(const std::filesystem::path& png) const;

private:
  HeightProfileResult profile_;
  report::Deformation deformation_;
  int width_ = 800, height_ = 450;
};

}  // namespace dingdent::viz
