#include "dingdent/common/format.h"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace dingdent {

std::string fixed(double v, int digits) {
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", digits, v);
  return text;
}

std::string fixedOrEmpty(double v, int digits) { return std::isfinite(v) ? fixed(v, digits) : std::string(); }

std::string pointText(double x, double y, double z) {
  std::ostringstream os;
  os << "(" << x << ", " << y << ", " << z << ")";
  return os.str();
}

std::string csvCell(const std::string& s, CsvNewlines newlines) {
  const bool as_spaces = newlines == CsvNewlines::AsSpaces;
  if (s.find_first_of(as_spaces ? ",\"\n\r" : ",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += "\"\"";
    else if (as_spaces && (c == '\n' || c == '\r')) out += ' ';
    else out += c;
  }
  return out + "\"";
}

}  // namespace dingdent
