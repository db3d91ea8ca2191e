#include "dingdent/common/format.h"

#include <cstdio>

namespace dingdent {

std::string fixed(double v, int digits) {
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", digits, v);
  return text;
}

}  // namespace dingdent
