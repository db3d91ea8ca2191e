#include "option_values.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "dingdent/common/error.h"

namespace dingdent::app {

Eigen::Vector3f parseXyzOption(const std::string& text, const std::string& option) {
  std::stringstream ss(text);
  std::string part;
  std::vector<float> values;
  while (std::getline(ss, part, ',')) {
    try {
      std::size_t used = 0;
      const float v = std::stof(part, &used);
      if (used != part.size() || !std::isfinite(v)) throw std::invalid_argument(part);
      values.push_back(v);
    } catch (const std::exception&) {
      throw InputError(option, "'" + text + "' is not X,Y,Z in mm");
    }
  }
  if (values.size() != 3) throw InputError(option, "'" + text + "' is not X,Y,Z in mm");
  return {values[0], values[1], values[2]};
}

}  // namespace dingdent::app
