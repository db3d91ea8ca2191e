#include "ply_header.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <string_view>

#include "dingdent/common/error.h"
#include "dingdent/common/printable.h"
#include "file_checks.h"
#include "text_tokens.h"

namespace dingdent::io::detail {
namespace {

constexpr std::uintmax_t kMaxHeaderBytes = 1 << 20;
constexpr std::uint64_t kMaxCount = std::uint64_t(1) << 36;

bool scalarType(std::string_view t, int& size, bool& integer, bool& is_signed) {
  struct T { const char* a; const char* b; int size; bool integer; bool is_signed; };
  static const T table[] = {
      {"char", "int8", 1, true, true},      {"uchar", "uint8", 1, true, false},   {"short", "int16", 2, true, true},
      {"ushort", "uint16", 2, true, false}, {"int", "int32", 4, true, true},      {"uint", "uint32", 4, true, false},
      {"float", "float32", 4, false, true}, {"double", "float64", 8, false, true}};
  for (const auto& e : table)
    if (t == e.a || t == e.b) {
      size = e.size; integer = e.integer; is_signed = e.is_signed;
      return true;
    }
  return false;
}

// Reads the binary data through a buffer, so that skipping runs of fixed-size records and
// reading millions of list lengths are both cheap.
class ByteCursor {
public:
  ByteCursor(const std::string& path, std::uintmax_t offset, std::uintmax_t size)
      : in_(path, std::ios::binary), pos_(offset), size_(size) {}
  std::uintmax_t remaining() const { return size_ - pos_; }
  bool skip(std::uintmax_t n) {
    if (n > remaining()) return false;
    pos_ += n;
    return true;
  }
  // Reads n <= 8 bytes at the cursor.
  bool read(int n, unsigned char* out) {
    if (static_cast<std::uintmax_t>(n) > remaining()) return false;
    if (pos_ < buf_start_ || pos_ + n > buf_start_ + buf_.size()) fill();
    if (pos_ + n > buf_start_ + buf_.size()) return false;
    std::copy_n(buf_.data() + (pos_ - buf_start_), n, out);
    pos_ += n;
    return true;
  }
  bool allWhitespaceToEnd() {
    while (remaining() > 0) {
      unsigned char c;
      if (!read(1, &c)) return false;
      if (!(c == 0 || c == ' ' || c == '\n' || c == '\r' || c == '\t')) return false;
    }
    return true;
  }

private:
  void fill() {
    const std::uintmax_t n = std::min<std::uintmax_t>(remaining(), 1 << 20);
    buf_.resize(static_cast<std::size_t>(n));
    buf_start_ = pos_;
    in_.clear();
    in_.seekg(static_cast<std::streamoff>(pos_));
    in_.read(reinterpret_cast<char*>(buf_.data()), static_cast<std::streamsize>(n));
    buf_.resize(static_cast<std::size_t>(std::max<std::streamsize>(in_.gcount(), 0)));
  }
  std::ifstream in_;
  std::uintmax_t pos_;
  std::uintmax_t size_;
  std::vector<unsigned char> buf_;
  std::uintmax_t buf_start_ = 0;
};

std::int64_t decodeCount(const unsigned char* b, int size, bool is_signed, bool big_endian) {
  std::uint64_t u = 0;
  for (int i = 0; i < size; ++i) {
    const int k = big_endian ? i : size - 1 - i;
    u = (u << 8) | b[k];
  }
  if (is_signed && size < 8 && (u >> (8 * size - 1)) & 1u) return static_cast<std::int64_t>(u) - (std::int64_t(1) << (8 * size));
  return static_cast<std::int64_t>(u);
}

// A face's corner list: a polygon needs at least three corners, anything shorter means the
// data is misread (or the file is broken).
bool isFaceList(const PlyElement& e, const PlyProperty& p) {
  return e.name == "face" && (p.name == "vertex_indices" || p.name == "vertex_index");
}

std::string elementWhere(const PlyElement& e, std::uint64_t i) {
  return e.name + " " + std::to_string(i) + " of " + std::to_string(e.count);
}

void walkBinary(const std::string& path, std::uintmax_t file_size, const PlyHeader& h) {
  const bool big = h.format == "binary_big_endian";
  ByteCursor cur(path, h.data_offset, file_size);
  for (const auto& e : h.elements) {
    const bool fixed = std::none_of(e.properties.begin(), e.properties.end(), [](const PlyProperty& p) { return p.is_list; });
    if (fixed) {
      std::uint64_t stride = 0;
      for (const auto& p : e.properties) stride += static_cast<std::uint64_t>(p.value_size);
      const std::uint64_t need = stride * e.count;
      if (!cur.skip(need))
        throw InputError(path, "truncated binary PLY: the header declares " + std::to_string(e.count) + " " + e.name +
                                   " elements (" + std::to_string(need) + " bytes) but only " +
                                   std::to_string(cur.remaining()) + " bytes are left");
      continue;
    }
    for (std::uint64_t i = 0; i < e.count; ++i) {
      for (const auto& p : e.properties) {
        if (!p.is_list) {
          if (!cur.skip(static_cast<std::uintmax_t>(p.value_size)))
            throw InputError(path, "truncated binary PLY: the data ends in " + elementWhere(e, i));
          continue;
        }
        unsigned char b[8];
        if (!cur.read(p.count_size, b)) throw InputError(path, "truncated binary PLY: the data ends in " + elementWhere(e, i));
        const std::int64_t n = decodeCount(b, p.count_size, p.count_signed, big);
        if (n < 0) throw InputError(path, "corrupt binary PLY: negative list length in " + elementWhere(e, i));
        if (isFaceList(e, p) && n < 3)
          throw InputError(path, "corrupt binary PLY: " + elementWhere(e, i) + " has " + std::to_string(n) +
                                     " corners (the header's counts may be wrong)");
        if (!cur.skip(static_cast<std::uintmax_t>(n) * static_cast<std::uintmax_t>(p.value_size)))
          throw InputError(path, "truncated binary PLY: the data ends in " + elementWhere(e, i) + " (list of " +
                                     std::to_string(n) + ")");
      }
    }
  }
  if (!cur.allWhitespaceToEnd())
    throw InputError(path, "binary PLY has data after the declared elements (the header's counts are wrong)");
}

void walkAscii(const std::string& path, const PlyHeader& h) {
  const std::string all = readFileBytes(path);
  if (!looksLikeText(all.substr(h.data_offset))) throw InputError(path, "ASCII PLY data contains binary bytes");
  const std::size_t header_lines =
      static_cast<std::size_t>(std::count(all.begin(), all.begin() + static_cast<std::ptrdiff_t>(h.data_offset), '\n'));
  TextLines data(all, h.data_offset);
  std::size_t line_no = header_lines;
  auto nextLine = [&](std::vector<std::string_view>& words) {
    for (std::string_view line; data.next(line);) {
      line_no = header_lines + data.number();
      words = splitWords(line);
      if (!words.empty()) return true;
    }
    return false;
  };
  std::vector<std::string_view> words;
  for (const auto& e : h.elements) {
    for (std::uint64_t i = 0; i < e.count; ++i) {
      if (!nextLine(words))
        throw InputError(path, "truncated ASCII PLY: the data ends before " + elementWhere(e, i) +
                                   " (the header's counts are wrong)");
      const std::string where = path + ":" + std::to_string(line_no);
      std::size_t w = 0;
      auto number = [&](bool integer) {
        double v = 0;
        if (w >= words.size()) throw InputError(where, "too few values for " + elementWhere(e, i));
        if (!parseDouble(words[w], v) || (integer && std::isfinite(v) && v != std::floor(v)))
          throw InputError(where, quotedToken(words[w]) + " is not a valid " + (integer ? "integer" : "number") +
                                      " in " + elementWhere(e, i));
        ++w;
        return v;
      };
      for (const auto& p : e.properties) {
        if (!p.is_list) {
          number(p.value_integer);
          continue;
        }
        const double n = number(true);
        if (!(n >= 0) || n > 1e9) throw InputError(where, "invalid list length in " + elementWhere(e, i));
        if (isFaceList(e, p) && n < 3)
          throw InputError(where, elementWhere(e, i) + " has " + std::to_string(static_cast<long long>(n)) + " corners");
        for (std::uint64_t k = 0; k < static_cast<std::uint64_t>(n); ++k) number(p.value_integer);
      }
      if (w != words.size())
        throw InputError(where, "too many values for " + elementWhere(e, i) + " (the header's counts are wrong)");
    }
  }
  if (nextLine(words))
    throw InputError(path + ":" + std::to_string(line_no),
                     "ASCII PLY has data after the declared elements (the header's counts are wrong)");
}

}  // namespace

const PlyProperty* PlyElement::find(const std::string& n) const {
  for (const auto& p : properties)
    if (p.name == n) return &p;
  return nullptr;
}

const PlyElement* PlyHeader::find(const std::string& n) const {
  for (const auto& e : elements)
    if (e.name == n) return &e;
  return nullptr;
}

PlyHeader checkPlyFile(const std::string& path, std::uintmax_t file_size) {
  const std::string head = readFileBytes(path, kMaxHeaderBytes);
  if (head.compare(0, 3, "ply") != 0 || head.size() < 4 || !(head[3] == '\n' || head[3] == '\r'))
    throw InputError(path, "not a PLY file (it does not start with 'ply')");
  PlyHeader h;
  bool ended = false;
  TextLines lines(head);
  std::string_view line;
  while (lines.next(line)) {
    if (!lines.complete()) break;  // an unfinished header line
    const std::size_t line_no = lines.number();
    if (std::find(line.begin(), line.end(), '\0') != line.end())
      throw InputError(path, "malformed PLY header (binary bytes in line " + std::to_string(line_no) + ")");
    const auto words = splitWords(line);
    if (words.empty()) continue;
    const std::string_view key = words[0];
    const std::string bad = "malformed PLY header line " + std::to_string(line_no) + ": " + quotedToken(line);
    if (line_no == 1) continue;  // "ply"
    if (key == "comment" || key == "obj_info") continue;
    if (key == "format") {
      if (words.size() != 3 || !(words[1] == "ascii" || words[1] == "binary_little_endian" || words[1] == "binary_big_endian"))
        throw InputError(path, bad);
      h.format = std::string(words[1]);
    } else if (key == "element") {
      PlyElement e;
      if (words.size() != 3 || !parseUnsigned(words[2], e.count)) throw InputError(path, bad);
      if (e.count > kMaxCount) throw InputError(path, "PLY header declares an absurd element count: " + std::string(words[2]));
      e.name = std::string(words[1]);
      h.elements.push_back(std::move(e));
    } else if (key == "property") {
      if (h.elements.empty()) throw InputError(path, bad + " (property before any element)");
      PlyProperty p;
      bool is_signed = false;
      if (words.size() == 5 && words[1] == "list") {
        bool count_integer = false;
        if (!scalarType(words[2], p.count_size, count_integer, p.count_signed) || !count_integer ||
            !scalarType(words[3], p.value_size, p.value_integer, is_signed))
          throw InputError(path, bad);
        p.is_list = true;
        p.name = std::string(words[4]);
      } else if (words.size() == 3) {
        if (!scalarType(words[1], p.value_size, p.value_integer, is_signed)) throw InputError(path, bad);
        p.value_signed = is_signed;
        p.name = std::string(words[2]);
      } else {
        throw InputError(path, bad);
      }
      h.elements.back().properties.push_back(std::move(p));
    } else if (key == "end_header") {
      ended = true;
      break;
    } else {
      throw InputError(path, bad);
    }
  }
  if (!ended) throw InputError(path, "malformed PLY header (no end_header line)");
  if (h.format.empty()) throw InputError(path, "malformed PLY header (no format line)");
  h.data_offset = lines.offset();
  const PlyElement* vertex = h.find("vertex");
  if (!vertex) throw InputError(path, "PLY file has no vertex element");
  for (const char* c : {"x", "y", "z"}) {
    const PlyProperty* p = vertex->find(c);
    if (!p || p->is_list) throw InputError(path, std::string("PLY vertex element has no scalar property ") + c);
  }
  if (const PlyElement* face = h.find("face"); face && face->count > 0) {
    const PlyProperty* p = face->find("vertex_indices");
    if (!p) p = face->find("vertex_index");
    if (!p || !p->is_list || !p->value_integer)
      throw InputError(path, "PLY face element has no integer list property vertex_indices");
  }
  if (h.format == "ascii")
    walkAscii(path, h);
  else
    walkBinary(path, file_size, h);
  return h;
}

}  // namespace dingdent::io::detail
