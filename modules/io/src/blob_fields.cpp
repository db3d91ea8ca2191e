#include "blob_fields.h"

#include <pcl/PCLPointCloud2.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include "dingdent/common/error.h"
#include "dingdent/common/printable.h"

namespace dingdent::io::detail {
namespace {

const pcl::PCLPointField* findField(const pcl::PCLPointCloud2& blob, const std::string& name) {
  for (const auto& f : blob.fields)
    if (f.name == name) return &f;
  return nullptr;
}

std::size_t typeSize(std::uint8_t datatype) {
  switch (datatype) {
    case pcl::PCLPointField::INT8: case pcl::PCLPointField::UINT8: return 1;
    case pcl::PCLPointField::INT16: case pcl::PCLPointField::UINT16: return 2;
    case pcl::PCLPointField::INT32: case pcl::PCLPointField::UINT32: case pcl::PCLPointField::FLOAT32: return 4;
    case pcl::PCLPointField::FLOAT64: return 8;
    default: return 8;  // INT64/UINT64 in newer PCL versions
  }
}

template <typename T>
T load(const std::uint8_t* p, bool swap) {
  unsigned char bytes[sizeof(T)];
  std::memcpy(bytes, p, sizeof(T));
  if (swap)
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(bytes[i], bytes[sizeof(T) - 1 - i]);
  T v;
  std::memcpy(&v, bytes, sizeof(T));
  return v;
}

// One field of one point as float. A finite double beyond float's range becomes the largest
// float of its sign, so that the range check rejects it ("coordinates out of range") rather
// than it passing for infinity and being dropped quietly.
float valueAt(const std::uint8_t* p, std::uint8_t datatype, bool swap) {
  switch (datatype) {
    case pcl::PCLPointField::INT8: return static_cast<float>(load<std::int8_t>(p, swap));
    case pcl::PCLPointField::UINT8: return static_cast<float>(load<std::uint8_t>(p, swap));
    case pcl::PCLPointField::INT16: return static_cast<float>(load<std::int16_t>(p, swap));
    case pcl::PCLPointField::UINT16: return static_cast<float>(load<std::uint16_t>(p, swap));
    case pcl::PCLPointField::INT32: return static_cast<float>(load<std::int32_t>(p, swap));
    case pcl::PCLPointField::UINT32: return static_cast<float>(load<std::uint32_t>(p, swap));
    case pcl::PCLPointField::FLOAT32: return load<float>(p, swap);
    case pcl::PCLPointField::FLOAT64: {
      const double d = load<double>(p, swap);
      if (std::isfinite(d) && d > std::numeric_limits<float>::max()) return std::numeric_limits<float>::max();
      if (std::isfinite(d) && d < -std::numeric_limits<float>::max()) return -std::numeric_limits<float>::max();
      return static_cast<float>(d);
    }
    default: return static_cast<float>(load<std::int64_t>(p, swap));
  }
}

struct Triple {
  const pcl::PCLPointField* f[3] = {nullptr, nullptr, nullptr};
  bool complete() const { return f[0] && f[1] && f[2]; }
};

Triple findTriple(const pcl::PCLPointCloud2& blob, const char* a, const char* b, const char* c) {
  Triple t;
  t.f[0] = findField(blob, a);
  t.f[1] = findField(blob, b);
  t.f[2] = findField(blob, c);
  return t;
}

void checkFits(const Triple& t, const pcl::PCLPointCloud2& blob, const std::string& path) {
  for (const auto* f : t.f)
    if (static_cast<std::size_t>(f->offset) + typeSize(f->datatype) > blob.point_step)
      throw InputError(path, "field " + quotedToken(f->name) + " lies outside the point record");
}

void extract(const Triple& t, const pcl::PCLPointCloud2& blob, std::size_t n, std::vector<Eigen::Vector3f>& out) {
  const bool swap = blob.is_bigendian != 0;
  out.resize(n);
  const std::uint8_t* data = blob.data.data();
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint8_t* rec = data + i * blob.point_step;
    for (int k = 0; k < 3; ++k) out[i][k] = valueAt(rec + t.f[k]->offset, t.f[k]->datatype, swap);
  }
}

}  // namespace

void pointsFromBlob(const pcl::PCLPointCloud2& blob, const std::string& path, RawScan& raw) {
  const Triple xyz = findTriple(blob, "x", "y", "z");
  if (!xyz.complete()) throw InputError(path, "has no x, y and z fields");
  const std::size_t n = static_cast<std::size_t>(blob.width) * blob.height;
  if (n > 0 && (blob.point_step == 0 || blob.data.size() / blob.point_step < n))
    throw InputError(path, "holds less point data than its header declares (" + std::to_string(n) + " points)");
  checkFits(xyz, blob, path);
  raw.width = blob.width;
  raw.height = blob.height;
  raw.organized = blob.height > 1;
  extract(xyz, blob, n, raw.points);

  Triple normals = findTriple(blob, "normal_x", "normal_y", "normal_z");
  if (!normals.complete()) normals = findTriple(blob, "nx", "ny", "nz");
  if (normals.complete()) {
    checkFits(normals, blob, path);
    extract(normals, blob, n, raw.normals);
  } else {
    raw.normals.clear();
  }
}

}  // namespace dingdent::io::detail
