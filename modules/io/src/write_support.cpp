#include "write_support.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <system_error>

#include "dingdent/common/error.h"

namespace dingdent::io::detail {

void checkWritable(const std::string& path) {
  if (path.empty()) throw InputError(path, "no output file name given");
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError(path, "cannot open for writing: is a directory");
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) throw InputError(path, std::string("cannot open for writing: ") + std::strerror(errno));
  std::fclose(f);
}

void checkWritten(const std::string& path, std::uintmax_t min_bytes, std::uintmax_t exact) {
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) throw InputError(path, "writing failed: " + ec.message());
  if (size < min_bytes || (exact != 0 && size != exact))
    throw InputError(path, "writing failed: the file has " + std::to_string(size) + " bytes, expected " +
                               std::to_string(exact != 0 ? exact : min_bytes) + (exact != 0 ? "" : " or more"));
}

}  // namespace dingdent::io::detail
