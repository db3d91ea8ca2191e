#include "text_file.h"

#include <fstream>
#include <sstream>
#include <system_error>

#include "dingdent/common/error.h"
#include "dingdent/common/temporary_output.h"

namespace dingdent::app {

void writeTextAtomically(const std::filesystem::path& path, const std::string& text) {
  TemporaryOutput output(temporaryPathFor(path, true));  // removed on a stop signal or an error
  const std::filesystem::path& tmp = output.path();
  {
    std::ofstream f(tmp, std::ios::binary);
    f << text;
    if (!f) throw InputError(path.string(), "cannot write");
  }
  output.commit([&] {
    std::error_code ec;
    std::filesystem::rename(tmp, path, ec);
    if (ec) throw InputError(path.string(), "cannot write (" + ec.message() + ")");
  });
}

std::string readWholeFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), "cannot open");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace dingdent::app
