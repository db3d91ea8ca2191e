#pragma once
#include <string>

namespace dingdent::viz::detail {
// RFC 4648 base64 with padding.
std::string base64(const std::string& bytes);
}  // namespace dingdent::viz::detail
