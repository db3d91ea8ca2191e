#pragma once
// Shared by the writers. Internal to the io module.
#include <cstdint>
#include <string>

namespace dingdent::io::detail {

// Creates (or truncates) the file to prove it can be written; throws InputError(path,
// "cannot open for writing: <reason>") otherwise. PCL's and VTK's writers report failure
// poorly (VTK not at all), so this is checked first.
void checkWritable(const std::string& path);

// Throws InputError(path, ...) unless the file now exists with at least min_bytes bytes
// (exactly `exact` bytes when exact != 0).
void checkWritten(const std::string& path, std::uintmax_t min_bytes, std::uintmax_t exact = 0);

}  // namespace dingdent::io::detail
