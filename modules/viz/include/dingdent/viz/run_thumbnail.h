#pragma once
// A small picture of a run for index.html, drawn without a display (a software z-buffer over
// the run's mesh, seen from the viewpoint of report.json, else from +z), coloured as
// report.html's 3D view colours it, with a dot per kept deformation in its type's colour.
#include <string>

#include "dingdent/viz/run_folder.h"

namespace dingdent::viz {

// PNG bytes; empty when the run has no mesh.
std::string runThumbnailPng(const RunFolder& run, int width = 240, int height = 160);

}  // namespace dingdent::viz
