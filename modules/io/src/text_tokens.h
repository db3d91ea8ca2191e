#pragma once
// Splitting header lines into words and parsing numbers without locale surprises.
// Internal to the io module.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace dingdent::io::detail {

std::vector<std::string_view> splitWords(std::string_view line);

// Whole-token parses: false when the token is not exactly a number of that kind.
bool parseDouble(std::string_view token, double& value);  // accepts nan, inf, leading '+'
bool parseUnsigned(std::string_view token, std::uint64_t& value);
bool parseSigned(std::string_view token, std::int64_t& value);

}  // namespace dingdent::io::detail
