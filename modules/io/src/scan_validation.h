#pragma once
// Turning what a format reader parsed into a checked Scan. Internal to the io module.
#include <string>

#include "dingdent/io/scan_reader.h"
#include "raw_scan.h"

namespace dingdent::io::detail {

// Drops points with non-finite coordinates, applies the normals policy, range-checks and
// fan-triangulates faces (remapping them past dropped points), scales to millimetres and
// builds the cloud (and mesh). Throws InputError(path, ...) for out-of-range coordinates
// or face indices and when no finite point is left.
Scan finalizeScan(const std::string& path, RawScan raw, const ScanReadOptions& options);

}  // namespace dingdent::io::detail
