#pragma once
// The length unit a PLY or PCD file states in its header. Neither format has a field for it,
// so tools that record it write a header comment; these are read (case-insensitive):
//   PLY:  comment units m     comment unit: mm     comment Units = millimetres
//   PCD:  # units m           # unit: mm
// i.e. a comment whose first word is "unit" or "units" (optionally followed by ":" or "="),
// then one of mm, millimeter(s)/millimetre(s), cm, centimeter(s)/centimetre(s), m,
// meter(s)/metre(s), in, inch(es). Other comments are ignored.
#include <optional>
#include <string>

namespace dingdent::io {

struct StatedUnits {
  double mm_per_unit = 1.0;  // 1000 for metres
  std::string name;          // the unit as the file wrote it ("m", "mm", "metres")
};

// The units stated in the header of a .ply or .pcd file; nothing for other formats, for a
// header without such a comment, or for a file that cannot be read (readScan reports that).
std::optional<StatedUnits> readStatedUnits(const std::string& path);

}  // namespace dingdent::io
