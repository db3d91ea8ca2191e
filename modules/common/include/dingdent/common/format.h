#pragma once
// Number formatting for text meant for people (titles, labels, HTML tables).
#include <string>

namespace dingdent {

// v with `digits` digits after the point, as printf's "%.*f" writes it.
std::string fixed(double v, int digits);

}  // namespace dingdent
