#include "pcd_header.h"

#include <algorithm>
#include <cstring>
#include <string_view>

#include "dingdent/common/error.h"
#include "dingdent/common/printable.h"
#include "file_checks.h"
#include "text_tokens.h"

namespace dingdent::io::detail {
namespace {

constexpr std::uintmax_t kMaxHeaderBytes = 1 << 20;
constexpr std::uint64_t kMaxPoints = std::uint64_t(1) << 36;  // far beyond any scan

std::uint64_t headerNumber(const std::string& path, const std::vector<std::string_view>& words) {
  std::uint64_t v = 0;
  if (words.size() != 2 || !parseUnsigned(words[1], v))
    throw InputError(path, "malformed PCD header line " + quotedToken(words[0]) + " (expected one non-negative integer)");
  return v;
}

std::uint32_t readLE32(const std::string& bytes, std::size_t at) {
  std::uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(bytes[at + i]);
  return v;
}

// What the header says beyond PcdHeader's own fields: the per-field lists and which lines
// were there, for the checks once the header is read.
struct HeaderLines {
  std::vector<std::uint64_t> sizes, counts;
  std::vector<char> types;
  bool have_fields = false, have_size = false, have_type = false, have_width = false, have_height = false,
       have_points = false, have_data = false;
};

// One header line's keyword and values (words: split, words[0] the keyword) into h and seen.
// Returns true at the DATA line, the header's last.
bool readHeaderLine(const std::string& path, const std::vector<std::string_view>& words, std::size_t line_no,
                    PcdHeader& h, HeaderLines& seen) {
  const std::string_view key = words[0];
  if (key == "VERSION") return false;
  if (key == "FIELDS" || key == "COLUMNS") {
    for (std::size_t i = 1; i < words.size(); ++i) h.fields.emplace_back(words[i]);
    seen.have_fields = true;
  } else if (key == "SIZE") {
    for (std::size_t i = 1; i < words.size(); ++i) {
      std::uint64_t s = 0;
      if (!parseUnsigned(words[i], s) || !(s == 1 || s == 2 || s == 4 || s == 8))
        throw InputError(path, "malformed PCD header: SIZE " + quotedToken(words[i]) + " is not 1, 2, 4 or 8");
      seen.sizes.push_back(s);
    }
    seen.have_size = true;
  } else if (key == "TYPE") {
    for (std::size_t i = 1; i < words.size(); ++i) {
      if (words[i].size() != 1 || std::strchr("IUF", words[i][0]) == nullptr)
        throw InputError(path, "malformed PCD header: TYPE " + quotedToken(words[i]) + " is not I, U or F");
      seen.types.push_back(words[i][0]);
    }
    seen.have_type = true;
  } else if (key == "COUNT") {
    for (std::size_t i = 1; i < words.size(); ++i) {
      std::uint64_t c = 0;
      if (!parseUnsigned(words[i], c) || c == 0 || c > 1u << 20)
        throw InputError(path, "malformed PCD header: COUNT " + quotedToken(words[i]));
      seen.counts.push_back(c);
    }
  } else if (key == "WIDTH") {
    h.width = headerNumber(path, words);
    seen.have_width = true;
  } else if (key == "HEIGHT") {
    h.height = headerNumber(path, words);
    seen.have_height = true;
  } else if (key == "POINTS") {
    h.points = headerNumber(path, words);
    seen.have_points = true;
  } else if (key == "VIEWPOINT") {
    if (words.size() != 8) throw InputError(path, "malformed PCD header: VIEWPOINT needs 7 numbers");
    for (std::size_t i = 1; i < 8; ++i) {
      double v = 0;
      if (!parseDouble(words[i], v)) throw InputError(path, "malformed PCD header: VIEWPOINT value " + quotedToken(words[i]));
    }
    h.has_viewpoint = true;
  } else if (key == "DATA") {
    if (words.size() != 2 || !(words[1] == "ascii" || words[1] == "binary" || words[1] == "binary_compressed"))
      throw InputError(path, "malformed PCD header: DATA must be ascii, binary or binary_compressed");
    h.data = std::string(words[1]);
    seen.have_data = true;
    return true;
  } else {
    throw InputError(path, "not a PCD file (unexpected header line " + std::to_string(line_no) + ")");
  }
  return false;
}

// The header's lines up to and including DATA, rejecting what PCL's parser would read
// otherwise than we do. Returns the offset of the data (the byte after the DATA line).
std::size_t readHeaderLines(const std::string& path, const std::string& head, PcdHeader& h, HeaderLines& seen) {
  TextLines lines(head);
  std::string_view line;
  while (lines.next(line)) {
    if (!lines.complete()) break;  // an unfinished header line
    const std::size_t line_no = lines.number();
    if (std::find(line.begin(), line.end(), '\0') != line.end())
      throw InputError(path, "not a PCD file (binary bytes in the header, line " + std::to_string(line_no) + ")");
    const auto words = splitWords(line);
    // PCL's parser ends the header at a line of blanks (it continues only past empty lines) and
    // splits fields at space, tab and CR only: either way it would read another header than
    // this one (found by fuzzing: tests/fuzz/regressions/pcd/).
    if (words.empty() && !line.empty())
      throw InputError(path, "not a PCD file (header line " + std::to_string(line_no) + " is blank but not empty)");
    if (words.empty() || words[0].front() == '#') continue;
    if (line.find_first_of("\f\v") != std::string_view::npos)
      throw InputError(path, "not a PCD file (form feed or vertical tab in header line " + std::to_string(line_no) + ")");
    if (readHeaderLine(path, words, line_no, h, seen)) break;
  }
  if (!seen.have_data) throw InputError(path, "not a PCD file (no complete header ending in a DATA line)");
  return lines.offset();
}

// PCL's header parser does not stop at DATA: it reads on, skipping empty, comment and VERSION
// lines, and takes any line starting with a header keyword as more header (a FIELDS line in
// binary data made it read out of bounds: found by fuzzing, tests/fuzz/regressions/pcd/).
void rejectMoreHeaderAfterData(const std::string& path, const std::string& head, std::size_t pos) {
  TextLines lines(head, pos);
  for (std::string_view next; lines.next(next);) {
    const std::size_t t = next.find_first_not_of(" \t\r\v\f");
    const std::string_view token = t == std::string_view::npos ? std::string_view() : next.substr(t);
    if (next.empty() || token.substr(0, 1) == "#" || token.substr(0, 7) == "VERSION") continue;
    for (const char* key : {"FIELDS", "COLUMNS", "SIZE", "TYPE", "COUNT", "WIDTH", "HEIGHT", "VIEWPOINT", "POINTS", "DATA"})
      if (token.substr(0, std::strlen(key)) == key)
        throw InputError(path, "malformed PCD: the data begins with a line PCL would read as more header ('" +
                                   std::string(key) + "')");
    break;
  }
}

// The header's lines agree with one another (one SIZE, TYPE and COUNT per field, WIDTH x
// HEIGHT = POINTS, within reason); fills the defaults (COUNT 1, HEIGHT 1, POINTS) and the
// bytes per point.
void checkHeaderAgrees(const std::string& path, HeaderLines& seen, PcdHeader& h) {
  if (!seen.have_fields || !seen.have_size || !seen.have_type || !seen.have_width)
    throw InputError(path, "malformed PCD header: FIELDS, SIZE, TYPE and WIDTH are required");
  if (seen.counts.empty()) seen.counts.assign(h.fields.size(), 1);
  if (h.fields.empty() || seen.sizes.size() != h.fields.size() || seen.types.size() != h.fields.size() ||
      seen.counts.size() != h.fields.size())
    throw InputError(path, "malformed PCD header: FIELDS, SIZE, TYPE and COUNT list different numbers of entries");
  for (std::size_t i = 0; i < seen.types.size(); ++i)
    if (seen.types[i] == 'F' && !(seen.sizes[i] == 4 || seen.sizes[i] == 8))
      throw InputError(path, "malformed PCD header: float field " + quotedToken(h.fields[i]) + " has size " +
                                 std::to_string(seen.sizes[i]));
  if (!seen.have_height) h.height = 1;
  if (h.width > kMaxPoints || h.height > kMaxPoints || h.width * h.height > kMaxPoints)
    throw InputError(path, "malformed PCD header: WIDTH x HEIGHT is absurdly large");
  if (!seen.have_points) h.points = h.width * h.height;
  if (h.points != h.width * h.height)
    throw InputError(path, "malformed PCD header: POINTS " + std::to_string(h.points) + " is not WIDTH x HEIGHT = " +
                               std::to_string(h.width * h.height));
  for (std::size_t i = 0; i < seen.sizes.size(); ++i) h.point_bytes += seen.sizes[i] * seen.counts[i];
}

// Compressed data: the two size words after the header agree with the header's points and
// with what the file holds (`available` bytes after the header).
void checkCompressedData(const std::string& path, const PcdHeader& h, std::uintmax_t available) {
  if (h.points == 0) return;
  if (available < 8) throw InputError(path, "truncated compressed PCD: no size words after the header");
  const std::string words = readFileBytes(path, h.data_offset + 8).substr(h.data_offset);
  const std::uint64_t compressed = readLE32(words, 0), uncompressed = readLE32(words, 4);
  if (uncompressed != h.points * h.point_bytes)
    throw InputError(path, "corrupt compressed PCD: it unpacks to " + std::to_string(uncompressed) +
                               " bytes but the header declares " + std::to_string(h.points) + " points of " +
                               std::to_string(h.point_bytes) + " bytes");
  if (compressed + 8 > available)
    throw InputError(path, "truncated compressed PCD: " + std::to_string(compressed) + " compressed bytes declared, " +
                               std::to_string(available - 8) + " present");
}

// ASCII data: text, and at least one non-blank line per declared point.
void checkAsciiData(const std::string& path, const PcdHeader& h) {
  const std::string all = readFileBytes(path);
  if (!looksLikeText(all.substr(h.data_offset)))
    throw InputError(path, "ASCII PCD data contains binary bytes");
  std::uint64_t lines = 0;
  TextLines data(all, h.data_offset);
  for (std::string_view line; data.next(line);)
    if (line.find_first_not_of(" \t\r") != std::string_view::npos) ++lines;
  if (lines < h.points)
    throw InputError(path, "truncated ASCII PCD: the header declares " + std::to_string(h.points) + " points but the data has " +
                               std::to_string(lines) + " lines");
}

}  // namespace

PcdHeader checkPcdFile(const std::string& path, std::uintmax_t file_size) {
  const std::string head = readFileBytes(path, kMaxHeaderBytes);
  PcdHeader h;
  HeaderLines seen;
  h.data_offset = readHeaderLines(path, head, h, seen);
  rejectMoreHeaderAfterData(path, head, h.data_offset);
  checkHeaderAgrees(path, seen, h);

  // The data holds what the header declares.
  const std::uintmax_t available = file_size - h.data_offset;
  if (h.data == "binary") {
    const std::uint64_t need = h.points * h.point_bytes;
    if (need > available)
      throw InputError(path, "truncated binary PCD: the header declares " + std::to_string(h.points) + " points (" +
                                 std::to_string(need) + " bytes) but only " + std::to_string(available) +
                                 " bytes follow the header");
  } else if (h.data == "binary_compressed") {
    checkCompressedData(path, h, available);
  } else {  // ascii: every point is one line
    checkAsciiData(path, h);
  }
  return h;
}

}  // namespace dingdent::io::detail
