#include "file_checks.h"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <system_error>

#include "dingdent/common/error.h"

namespace dingdent::io::detail {
namespace fs = std::filesystem;

std::uintmax_t checkInputFile(const std::string& path) {
  if (path.empty()) throw InputError(path, "no file name given");
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (ec || !fs::exists(status)) {
    if (ec && ec != std::errc::no_such_file_or_directory)
      throw InputError(path, "cannot access: " + ec.message());
    throw InputError(path, "no such file");
  }
  if (fs::is_directory(status)) throw InputError(path, "is a directory, not a scan file");
  if (!fs::is_regular_file(status)) throw InputError(path, "is not a regular file");
  if (::access(path.c_str(), R_OK) != 0)
    throw InputError(path, std::string("is not readable: ") + std::strerror(errno));
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) throw InputError(path, "cannot read its size: " + ec.message());
  if (size == 0) throw InputError(path, "is empty (0 bytes)");
  // access() answers for the real user id; opening is the real test.
  std::ifstream probe(path, std::ios::binary);
  if (!probe) throw InputError(path, std::string("cannot be opened for reading: ") + std::strerror(errno));
  return size;
}

std::string readFileBytes(const std::string& path, std::uintmax_t max_bytes) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, std::string("cannot be opened for reading: ") + std::strerror(errno));
  std::error_code ec;
  std::uintmax_t size = fs::file_size(path, ec);
  if (ec) throw InputError(path, "cannot read its size: " + ec.message());
  size = std::min(size, max_bytes);
  std::string bytes(static_cast<std::size_t>(size), '\0');
  if (size > 0 && !in.read(&bytes[0], static_cast<std::streamsize>(size)))
    throw InputError(path, "read error after " + std::to_string(in.gcount()) + " bytes");
  return bytes;
}

bool looksLikeText(const std::string& bytes) {
  std::size_t control = 0;
  for (const char ch : bytes) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == 0) return false;
    if (c < 32 && c != '\t' && c != '\n' && c != '\r' && c != '\f' && c != '\v') ++control;
  }
  // A stray control character may occur in a hand-edited file; binary data has many.
  return control * 1000 <= bytes.size();
}

std::string lowerExtension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

}  // namespace dingdent::io::detail
