#pragma once
// The inspection palette, shared by the 3D scene, the plots and the HTML page so a colour
// means the same thing everywhere.
#include <array>
#include <string>

#include "dingdent/report/deformation.h"

namespace dingdent::viz {

using Rgb = std::array<double, 3>;  // 0..1

// The s ramp of writers.ply's vertex colours: blue (0) .. green .. yellow .. red (1).
// The scene maps s from 0 to twice the threshold onto it, as mesh.ply's colours do.
Rgb rampColor(double t);
inline constexpr int kRampStops = 5;

// The deviation map's diverging ramp for t in [-1, 1]: blue (below the reference, dent side)
// .. white (0) .. red (above, ding side), as surface-inspection software colours it.
Rgb divergingColor(double t);

Rgb deformationColor(report::DeformationType type);  // ding: magenta, dent: cyan
Rgb rejectedColor();                                  // muted grey
Rgb featureVoxelColor();
Rgb profileLineColor();
Rgb thresholdColor();

std::array<unsigned char, 3> toBytes(const Rgb& c);
std::string toHex(const Rgb& c);  // "#rrggbb"

}  // namespace dingdent::viz
