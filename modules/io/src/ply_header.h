#pragma once
// Our own pass over a PLY file before PCL's reader sees it: the header is parsed, and the
// data is walked element by element (binary: list lengths are followed; ASCII: one element
// per line, every token a number) to make sure the file really holds what the header
// declares. PCL trusts the counts, so a lying or truncated file could otherwise make it read
// garbage or allocate absurdly. Internal to the io module.
#include <cstdint>
#include <string>
#include <vector>

namespace dingdent::io::detail {

struct PlyProperty {
  std::string name;
  bool is_list = false;
  int value_size = 0;        // bytes of a scalar value, or of each list item
  bool value_integer = false;
  bool value_signed = false;  // of a scalar
  int count_size = 0;        // bytes of a list's length (lists only)
  bool count_signed = false;
};

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> properties;
  const PlyProperty* find(const std::string& name) const;
};

struct PlyHeader {
  std::string format;  // "ascii", "binary_little_endian", "binary_big_endian"
  std::vector<PlyElement> elements;
  std::uintmax_t data_offset = 0;
  const PlyElement* find(const std::string& name) const;
};

// Throws InputError(path, ...) when the header is malformed, there is no vertex element
// with x y z, or the data does not match the declared counts.
PlyHeader checkPlyFile(const std::string& path, std::uintmax_t file_size);

}  // namespace dingdent::io::detail
