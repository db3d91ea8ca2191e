#pragma once
// Formatting for text meant for people (titles, labels, HTML tables) and for CSV files.
#include <string>

namespace dingdent {

// v with `digits` digits after the point, as printf's "%.*f" writes it.
std::string fixed(double v, int digits);

// A point for a log line: "(x, y, z)", each as an ostream writes it (6 significant digits).
std::string pointText(double x, double y, double z);

// s as one CSV cell: as it is, or, when it holds a comma, a quote or a newline, in quotes with
// each quote doubled (RFC 4180).
std::string csvCell(const std::string& s);

}  // namespace dingdent
