// .xyz / .txt: our own parser. One point per line: "x y z" or "x y z nx ny nz", separated by
// spaces, tabs or commas; '#' starts a comment; blank lines are skipped. The first point line
// decides whether the file has normals, every other line must have the same count.
#include <cmath>
#include <string_view>

#include "dingdent/common/error.h"
#include "dingdent/common/printable.h"
#include "file_checks.h"
#include "format_readers.h"
#include "scan_limits.h"
#include "text_tokens.h"

namespace dingdent::io::detail {
namespace {

bool isSeparator(char c) { return c == ' ' || c == '\t' || c == ',' || c == '\r' || c == '\f' || c == '\v'; }

}  // namespace

RawScan readXyz(const std::string& path, std::uintmax_t) {
  const std::string all = readFileBytes(path);
  if (!looksLikeText(all)) throw InputError(path, "not a text point file (it contains binary bytes)");
  RawScan raw;
  raw.format = "xyz";
  int columns = 0;  // 3 or 6 once the first point line is seen
  std::size_t first_line = 0;
  detail::TextLines lines(all, all.compare(0, 3, "\xEF\xBB\xBF") == 0 ? 3 : 0);  // after a UTF-8 byte order mark
  std::string_view line;
  std::string_view tokens[7];
  while (lines.next(line)) {
    const std::size_t line_no = lines.number();
    const std::size_t hash = line.find('#');
    if (hash != std::string_view::npos) line = line.substr(0, hash);
    int count = 0;
    std::size_t i = 0;
    while (i < line.size()) {
      while (i < line.size() && isSeparator(line[i])) ++i;
      const std::size_t start = i;
      while (i < line.size() && !isSeparator(line[i])) ++i;
      if (i > start) {
        if (count < 7) tokens[count] = line.substr(start, i - start);
        ++count;
      }
    }
    if (count == 0) continue;
    const std::string where = path + ":" + std::to_string(line_no);
    if (columns == 0) {
      if (count != 3 && count != 6)
        throw InputError(where, "expected 3 numbers (x y z) or 6 (x y z nx ny nz), found " + std::to_string(count));
      columns = count;
      first_line = line_no;
    } else if (count != columns) {
      throw InputError(where, "expected " + std::to_string(columns) + " numbers like line " + std::to_string(first_line) +
                                  ", found " + std::to_string(count));
    }
    double v[6];
    for (int k = 0; k < count; ++k) {
      if (!parseDouble(tokens[k], v[k]))
        throw InputError(where, quotedToken(tokens[k]) + " is not a number");
      if (k < 3 && std::isfinite(v[k]) && std::fabs(v[k]) > kMaxCoordinate)
        throw InputError(where, "coordinates out of range (" + std::string(tokens[k]) + ")");
    }
    raw.points.emplace_back(static_cast<float>(v[0]), static_cast<float>(v[1]), static_cast<float>(v[2]));
    if (columns == 6) raw.normals.emplace_back(static_cast<float>(v[3]), static_cast<float>(v[4]), static_cast<float>(v[5]));
  }
  raw.width = static_cast<std::uint32_t>(raw.points.size());
  raw.height = 1;
  return raw;
}

}  // namespace dingdent::io::detail
