#pragma once
// One parser per file format, each returning the file's content unchecked (validation,
// dropping and scaling happen in scan_validation.cpp). Each throws InputError(path, ...)
// when the file cannot be parsed. Internal to the io module.
#include <cstdint>
#include <string>

#include "raw_scan.h"

namespace dingdent::io::detail {

RawScan readPcd(const std::string& path, std::uintmax_t file_size);
RawScan readPly(const std::string& path, std::uintmax_t file_size);
RawScan readObj(const std::string& path, std::uintmax_t file_size);
RawScan readStl(const std::string& path, std::uintmax_t file_size);
RawScan readXyz(const std::string& path, std::uintmax_t file_size);

}  // namespace dingdent::io::detail
