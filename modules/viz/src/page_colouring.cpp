#include "page_colouring.h"

#include <algorithm>
#include <cmath>

#include "dingdent/common/format.h"

namespace dingdent::viz::detail {

Rgb SurfaceColouring::colorAt(double value) const {
  if (!values) return {0.7, 0.7, 0.7};
  const double t = hi > lo ? (value - lo) / (hi - lo) : 0.0;
  if (!diverging) return rampColor(t);
  return divergingColor(2.0 * std::clamp(std::isfinite(t) ? t : 0.5, 0.0, 1.0) - 1.0);  // the deviation map's ramp
}

SurfaceColouring chooseColouring(const RunFolder& run, bool prefer_deviation) {
  SurfaceColouring c;
  if (!run.vertex_deviation.empty() && (prefer_deviation || run.vertex_s.empty())) {
    double extent = 0.0;
    for (float v : run.vertex_deviation)
      if (std::isfinite(v)) extent = std::max(extent, static_cast<double>(std::fabs(v)));
    c.values = &run.vertex_deviation;
    c.name = "deviation";
    c.diverging = true;
    c.hi = std::max(extent, 1e-3);
    c.lo = -c.hi;
    c.legend = "Deviation from the fitted surface, mm: blue " + fixed(c.lo, 2) + " (in), white 0, red +" + fixed(c.hi, 2) + " (out)";
  } else if (!run.vertex_s.empty()) {
    c.values = &run.vertex_s;
    c.name = "s";
    double top = run.analysis ? 2.0 * run.analysis->threshold : 0.0;
    if (!(top > 0.0))
      for (float v : run.vertex_s)
        if (std::isfinite(v)) top = std::max(top, static_cast<double>(v));
    c.hi = std::max(top, 1e-9);
    c.legend = "Octree metric s: blue 0 (smooth) to red " + fixed(c.hi, 4) + " (twice the threshold) and above";
  } else {
    c.legend = "Grey: the mesh has no per-vertex s or deviation";
  }
  return c;
}

}  // namespace dingdent::viz::detail
