#include "text_file.h"

#include <fstream>
#include <system_error>

#include "dingdent/common/error.h"

namespace dingdent::app {

void writeTextAtomically(const std::filesystem::path& path, const std::string& text) {
  const std::filesystem::path tmp = path.string() + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary);
    f << text;
    if (!f) throw InputError(path.string(), "cannot write");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw InputError(path.string(), "cannot write (" + ec.message() + ")");
}

}  // namespace dingdent::app
