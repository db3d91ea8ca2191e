#pragma once
// Reading x y z (and normals) out of PCL's untyped point blob, whatever numeric type each
// field has in the file (float, double, or an integer type). Internal to the io module.
#include <string>

#include "raw_scan.h"

namespace pcl {
struct PCLPointCloud2;
}

namespace dingdent::io::detail {

// Fills raw.points (and raw.normals when normal_x/y/z or nx/ny/nz all exist), width,
// height and organized. Throws InputError(path, ...) when x, y or z is missing or the blob
// is shorter than its header says.
void pointsFromBlob(const pcl::PCLPointCloud2& blob, const std::string& path, RawScan& raw);

}  // namespace dingdent::io::detail
