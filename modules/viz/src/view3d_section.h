#pragma once
// The "3D view" section of report.html: the run's mesh reduced for display (DisplayMesh),
// coloured by the vertex deviation when mesh.ply has one, else by s, with a marker per
// deformation linked to the tables' rows (data-marker), and three.js inlined through an
// import map of data: URLs, so the page still opens from file:// with nothing else.
#include <cstddef>
#include <sstream>
#include <string>

#include "dingdent/viz/run_folder.h"

namespace dingdent::viz::detail {

struct View3dSummary {
  bool shown = false;            // false: the page says in one line why there is no 3D view
  std::string note;              // why not
  std::size_t triangles = 0;     // drawn
  std::size_t source_triangles = 0;
  std::size_t bytes = 0;         // of the section, three.js included
};

// The section's style sheet, for the page's <head>.
const char* view3dStyle();

View3dSummary writeView3d(std::ostringstream& h, const RunFolder& run);

// The rows' marker keys: "d<id>" for a kept deformation, "r<id>" for a rejected segment.
std::string markerKey(const InspectedDeformation& item);

}  // namespace dingdent::viz::detail
