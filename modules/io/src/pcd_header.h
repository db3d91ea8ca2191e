#pragma once
// Our own look at a PCD file's header before PCL's reader sees the file: PCL trusts the
// header's counts, so a truncated or lying file could make it read past the data or
// allocate absurdly. Internal to the io module.
#include <Eigen/Core>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace dingdent::io::detail {

struct PcdHeader {
  std::vector<std::string> fields;
  std::uint64_t width = 0, height = 0, points = 0;
  std::uint64_t point_bytes = 0;   // one record in binary form
  std::string data;                // "ascii", "binary", "binary_compressed"
  std::uintmax_t data_offset = 0;  // first byte after the DATA line
  bool has_viewpoint = false;
};

// Throws InputError(path, ...) when the header is malformed or the data cannot hold what
// the header declares.
PcdHeader checkPcdFile(const std::string& path, std::uintmax_t file_size);

}  // namespace dingdent::io::detail
