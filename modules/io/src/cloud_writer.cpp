// writeCloud: .ply and .pcd binary through PCL, .xyz / .txt ASCII by us.
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <exception>

#include "dingdent/common/error.h"
#include "dingdent/io/scan_writer.h"
#include "file_checks.h"
#include "dingdent/io/quiet_libraries.h"
#include "write_support.h"

namespace dingdent::io {
namespace {

void writeXyz(const std::string& path, const Cloud& cloud, bool with_normals) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) throw InputError(path, std::string("cannot open for writing: ") + std::strerror(errno));
  bool ok = true;
  for (const auto& p : cloud) {
    int r = with_normals ? std::fprintf(f, "%.9g %.9g %.9g %.9g %.9g %.9g\n", p.x, p.y, p.z, p.normal_x, p.normal_y, p.normal_z)
                         : std::fprintf(f, "%.9g %.9g %.9g\n", p.x, p.y, p.z);
    if (r < 0) {
      ok = false;
      break;
    }
  }
  const int err = errno;
  if (std::fclose(f) != 0) ok = false;
  if (!ok) throw InputError(path, std::string("writing failed: ") + std::strerror(err));
}

template <typename PointT>
int writeWithPcl(const std::string& path, const pcl::PointCloud<PointT>& cloud, bool ply) {
  return ply ? pcl::io::savePLYFileBinary(path, cloud) : pcl::io::savePCDFileBinary(path, cloud);
}

}  // namespace

void writeCloud(const std::string& path, const Cloud& cloud, bool with_normals) {
  const std::string ext = detail::lowerExtension(path);
  const bool ply = ext == ".ply", pcd = ext == ".pcd", xyz = ext == ".xyz" || ext == ".txt";
  if (!ply && !pcd && !xyz)
    throw InputError(path, "unknown cloud format '" + ext + "' (supported: .ply, .pcd, .xyz, .txt)");
  if (cloud.empty()) throw InputError(path, "cannot write an empty cloud");
  detail::checkWritable(path);
  if (xyz) {
    writeXyz(path, cloud, with_normals);
    return;
  }
  int status = -1;
  try {
    QuietLibraries quiet;
    if (with_normals) {
      status = writeWithPcl(path, cloud, ply);
    } else {
      pcl::PointCloud<pcl::PointXYZ> xyz_cloud;
      xyz_cloud.resize(cloud.size());
      for (std::size_t i = 0; i < cloud.size(); ++i) xyz_cloud[i] = pcl::PointXYZ(cloud[i].x, cloud[i].y, cloud[i].z);
      xyz_cloud.width = cloud.width;
      xyz_cloud.height = cloud.height;
      if (static_cast<std::size_t>(xyz_cloud.width) * xyz_cloud.height != xyz_cloud.size()) {
        xyz_cloud.width = static_cast<std::uint32_t>(xyz_cloud.size());
        xyz_cloud.height = 1;
      }
      xyz_cloud.is_dense = cloud.is_dense;
      status = writeWithPcl(path, xyz_cloud, ply);
    }
  } catch (const std::exception& e) {
    throw InputError(path, std::string("writing failed: ") + e.what());
  }
  if (status < 0) throw InputError(path, "writing failed (PCL's writer returned " + std::to_string(status) + ")");
  detail::checkWritten(path, cloud.size() * 12);
}

}  // namespace dingdent::io
