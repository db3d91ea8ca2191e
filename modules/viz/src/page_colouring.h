#pragma once
// What report.html's 3D view and the index's thumbnails colour the surface by: the vertex
// deviation when mesh.ply has one (signed, blue-white-red over +-its largest magnitude), else
// s (the ramp of the still images, 0 to twice the threshold), else nothing (grey).
#include <string>
#include <vector>

#include "dingdent/viz/colors.h"
#include "dingdent/viz/run_folder.h"

namespace dingdent::viz::detail {

struct SurfaceColouring {
  const std::vector<float>* values = nullptr;  // per vertex of run.mesh; null: grey
  std::string name;                            // "deviation", "s" or ""
  std::string legend;                          // one sentence for the page
  double lo = 0.0, hi = 1.0;                   // the colour table's range
  bool diverging = false;

  Rgb colorAt(double value) const;  // the table's colour at value (clamped)
};

// prefer_deviation false: s when the mesh has it (a thumbnail, where the deviation map's white
// zero would vanish into the page's light background).
SurfaceColouring chooseColouring(const RunFolder& run, bool prefer_deviation = true);

}  // namespace dingdent::viz::detail
