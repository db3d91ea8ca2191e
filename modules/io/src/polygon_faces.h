#pragma once
// Copying PCL's polygon list into RawScan's flat face arrays. Internal to the io module.
#include <vector>

#include "raw_scan.h"

namespace pcl {
struct Vertices;
}

namespace dingdent::io::detail {

void facesFromPolygons(const std::vector<pcl::Vertices>& polygons, RawScan& raw);

}  // namespace dingdent::io::detail
