#include "dingdent/viz/colors.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace dingdent::viz {

Rgb rampColor(double t) {
  static const double stops[kRampStops][3] = {
      {0.19, 0.25, 0.62}, {0.13, 0.57, 0.55}, {0.37, 0.79, 0.38}, {0.99, 0.85, 0.22}, {0.84, 0.15, 0.16}};
  t = std::clamp(std::isfinite(t) ? t : 0.0, 0.0, 1.0);
  const double x = t * (kRampStops - 1);
  const int i = std::min(kRampStops - 2, static_cast<int>(x));
  const double f = x - i;
  return {(1 - f) * stops[i][0] + f * stops[i + 1][0], (1 - f) * stops[i][1] + f * stops[i + 1][1],
          (1 - f) * stops[i][2] + f * stops[i + 1][2]};
}

Rgb divergingColor(double t) {
  // ColorBrewer RdBu's ends and middle tones, zero pure white so "on the reference" reads as
  // no colour at all.
  static const double stops[5][3] = {
      {0.13, 0.40, 0.67}, {0.57, 0.77, 0.87}, {1.0, 1.0, 1.0}, {0.96, 0.65, 0.51}, {0.70, 0.09, 0.17}};
  t = std::clamp(std::isfinite(t) ? t : 0.0, -1.0, 1.0);
  const double x = (t + 1.0) * 2.0;
  const int i = std::min(3, static_cast<int>(x));
  const double f = x - i;
  return {(1 - f) * stops[i][0] + f * stops[i + 1][0], (1 - f) * stops[i][1] + f * stops[i + 1][1],
          (1 - f) * stops[i][2] + f * stops[i + 1][2]};
}

Rgb deformationColor(report::DeformationType type) {
  return type == report::DeformationType::Ding ? Rgb{0.93, 0.16, 0.82} : Rgb{0.0, 0.86, 1.0};
}
Rgb rejectedColor() { return {0.55, 0.55, 0.58}; }
Rgb featureVoxelColor() { return {0.30, 0.30, 0.36}; }
Rgb profileLineColor() { return {0.0, 0.0, 0.0}; }
Rgb thresholdColor() { return {0.84, 0.15, 0.16}; }

std::array<unsigned char, 3> toBytes(const Rgb& c) {
  std::array<unsigned char, 3> b{};
  for (int k = 0; k < 3; ++k) b[k] = static_cast<unsigned char>(std::lround(255.0 * std::clamp(c[k], 0.0, 1.0)));
  return b;
}

std::string toHex(const Rgb& c) {
  const auto b = toBytes(c);
  char text[8];
  std::snprintf(text, sizeof text, "#%02x%02x%02x", b[0], b[1], b[2]);
  return text;
}

}  // namespace dingdent::viz
