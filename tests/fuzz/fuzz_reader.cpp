// libFuzzer target for one scan reader: the input bytes are written to a temporary file with
// the format's extension (DINGDENT_FUZZ_EXT, e.g. ".ply") and read with dingdent::io::readScan,
// exactly as `dingdent run` reads a scan. A dingdent::InputError is the expected outcome for
// garbage; any other exception, a crash or a sanitizer report is a finding.
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <unistd.h>

#include <cmath>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "dingdent/common/error.h"
#include "dingdent/io/scan_reader.h"

#ifndef DINGDENT_FUZZ_EXT
#error "DINGDENT_FUZZ_EXT must name the extension, e.g. \".ply\""
#endif

namespace {

// One file per process, reused for every input.
const std::string& scratchPath() {
  static const std::string path = [] {
    const char* dir = std::getenv("TMPDIR");
    std::string base = dir && *dir ? dir : "/tmp";
    return base + "/dingdent-fuzz-" + std::to_string(::getpid()) + DINGDENT_FUZZ_EXT;
  }();
  return path;
}

struct RemoveAtExit {
  ~RemoveAtExit() { std::remove(scratchPath().c_str()); }
} remove_at_exit;

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = scratchPath();
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) std::abort();
  if (size && std::fwrite(data, 1, size, f) != size) std::abort();
  std::fclose(f);
  try {
    const dingdent::io::Scan scan = dingdent::io::readScan(path);
    // A scan that was accepted must be usable: touch what a stage would touch.
    if (!scan.cloud || scan.cloud->empty()) std::abort();
    for (const auto& p : scan.cloud->points)  // the reader's contract: only finite points
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) std::abort();
    if (scan.mesh) {
      const auto n = scan.mesh->vertices.size();
      for (const auto& t : scan.mesh->triangles)
        for (int k = 0; k < 3; ++k)
          if (t[k] < 0 || static_cast<std::size_t>(t[k]) >= n) std::abort();
    }
  } catch (const dingdent::InputError&) {
  }
  return 0;
}
