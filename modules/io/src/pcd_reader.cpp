// .pcd through PCL's reader, after our own header check (pcd_header.cpp).
#include <pcl/PCLPointCloud2.h>
#include <pcl/io/pcd_io.h>

#include <exception>

#include "blob_fields.h"
#include "dingdent/common/error.h"
#include "format_readers.h"
#include "pcd_header.h"
#include "dingdent/io/quiet_libraries.h"

namespace dingdent::io::detail {

RawScan readPcd(const std::string& path, std::uintmax_t file_size) {
  const PcdHeader header = checkPcdFile(path, file_size);
  RawScan raw;
  raw.format = "pcd";
  if (header.points == 0) return raw;  // PCL refuses to read an empty cloud; "no finite points" follows
  pcl::PCLPointCloud2 blob;
  Eigen::Vector4f origin = Eigen::Vector4f::Zero();
  Eigen::Quaternionf orientation = Eigen::Quaternionf::Identity();
  int status = -1;
  try {
    QuietLibraries quiet;
    status = pcl::io::loadPCDFile(path, blob, origin, orientation);
  } catch (const std::exception& e) {
    throw InputError(path, std::string("cannot parse PCD: ") + e.what());
  }
  if (status < 0) throw InputError(path, "cannot parse PCD (PCL's reader failed with code " + std::to_string(status) + ")");
  pointsFromBlob(blob, path, raw);
  if (raw.points.size() != header.points)
    throw InputError(path, "PCD data holds " + std::to_string(raw.points.size()) + " points, the header declares " +
                               std::to_string(header.points));
  if (header.has_viewpoint) {
    raw.viewpoint = origin.head<3>();
    raw.viewpoint_default = origin.head<3>().isZero() && orientation.coeffs() == Eigen::Quaternionf::Identity().coeffs();
  }
  return raw;
}

}  // namespace dingdent::io::detail
