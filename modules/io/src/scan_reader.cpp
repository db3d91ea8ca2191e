// readScan: the checks every file gets, then the reader its extension names, then the
// common validation.
#include "dingdent/io/scan_reader.h"

#include <exception>
#include <new>

#include "dingdent/common/error.h"
#include "file_checks.h"
#include "format_readers.h"
#include "scan_validation.h"

namespace dingdent::io {

std::string supportedScanExtensions() { return ".pcd, .ply, .obj, .stl, .xyz, .txt"; }

Scan readScan(const std::string& path, const ScanReadOptions& options) {
  const std::string ext = detail::lowerExtension(path);
  using Reader = detail::RawScan (*)(const std::string&, std::uintmax_t);
  Reader reader = nullptr;
  if (ext == ".pcd") reader = detail::readPcd;
  else if (ext == ".ply") reader = detail::readPly;
  else if (ext == ".obj") reader = detail::readObj;
  else if (ext == ".stl") reader = detail::readStl;
  else if (ext == ".xyz" || ext == ".txt") reader = detail::readXyz;
  const std::uintmax_t size = detail::checkInputFile(path);
  if (!reader)
    throw InputError(path, "unknown scan format '" + (ext.empty() ? std::string("(no extension)") : ext) +
                               "' (supported: " + supportedScanExtensions() + ")");
  try {
    return detail::finalizeScan(path, reader(path, size), options);
  } catch (const InputError&) {
    throw;
  } catch (const std::bad_alloc&) {
    throw InputError(path, "too large to read into memory");
  } catch (const std::exception& e) {
    throw InputError(path, std::string("cannot read: ") + e.what());
  }
}

}  // namespace dingdent::io
