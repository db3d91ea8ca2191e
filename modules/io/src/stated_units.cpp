#include "dingdent/io/stated_units.h"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <string_view>
#include <vector>

#include "file_checks.h"

namespace dingdent::io {
namespace {

constexpr std::size_t kHeaderBytes = 64 * 1024;  // the unit comment is in the header

std::string lower(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

std::optional<double> mmPerUnit(const std::string& unit) {
  if (unit == "mm" || unit == "millimeter" || unit == "millimeters" || unit == "millimetre" || unit == "millimetres") return 1.0;
  if (unit == "cm" || unit == "centimeter" || unit == "centimeters" || unit == "centimetre" || unit == "centimetres") return 10.0;
  if (unit == "m" || unit == "meter" || unit == "meters" || unit == "metre" || unit == "metres") return 1000.0;
  if (unit == "in" || unit == "inch" || unit == "inches") return 25.4;
  return std::nullopt;
}

// The words of a comment's text, with ':' and '=' as separators too ("unit:mm", "units = m").
std::vector<std::string> commentWords(std::string_view text) {
  std::vector<std::string> words;
  std::string word;
  for (const char c : text) {
    if (std::isspace(static_cast<unsigned char>(c)) || c == ':' || c == '=') {
      if (!word.empty()) words.push_back(lower(word));
      word.clear();
    } else {
      word += c;
    }
  }
  if (!word.empty()) words.push_back(lower(word));
  return words;
}

// The units of one comment's text (after "comment" or "#"), if it states them.
std::optional<StatedUnits> unitsOfComment(std::string_view text) {
  const auto words = commentWords(text);
  if (words.size() != 2 || (words[0] != "unit" && words[0] != "units")) return std::nullopt;
  const auto scale = mmPerUnit(words[1]);
  if (!scale) return std::nullopt;
  return StatedUnits{*scale, words[1]};
}

}  // namespace

std::optional<StatedUnits> readStatedUnits(const std::string& path) {
  const std::string ext = detail::lowerExtension(path);
  if (ext != ".ply" && ext != ".pcd") return std::nullopt;
  std::ifstream in(path, std::ios::binary);
  std::string line;
  std::size_t read = 0;
  while (read < kHeaderBytes && std::getline(in, line)) {
    read += line.size() + 1;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::string_view l(line);
    std::optional<StatedUnits> units;
    if (ext == ".ply") {
      if (l == "end_header") return std::nullopt;
      if (l.substr(0, 8) == "comment ") units = unitsOfComment(l.substr(8));
    } else {
      if (l.substr(0, 4) == "DATA") return std::nullopt;
      if (l.substr(0, 1) == "#") units = unitsOfComment(l.substr(1));
    }
    if (units) return units;
  }
  return std::nullopt;
}

}  // namespace dingdent::io
