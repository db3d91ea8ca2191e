#pragma once
// Formatting for text meant for people (titles, labels, HTML tables) and for CSV files.
#include <string>

namespace dingdent {

// v with `digits` digits after the point, as printf's "%.*f" writes it.
std::string fixed(double v, int digits);
// The same, or "" when v is not finite (an empty table cell for a missing value).
std::string fixedOrEmpty(double v, int digits);

// A point for a log line: "(x, y, z)", each as an ostream writes it (6 significant digits).
std::string pointText(double x, double y, double z);

// What a CSV cell does with line breaks: keeps them inside its quotes (RFC 4180), or turns
// each \n and \r into a space, for files read a line per row (batch's summary.csv).
enum class CsvNewlines { Keep, AsSpaces };
// s as one CSV cell: as it is, or, when it holds a comma, a quote or a line break (with Keep:
// a \n), in quotes with each quote doubled (RFC 4180).
std::string csvCell(const std::string& s, CsvNewlines newlines = CsvNewlines::Keep);

}  // namespace dingdent
