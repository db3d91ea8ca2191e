#pragma once
// A tiny experiment for the CLI tests (tests/experiment, tests/cluster): scans/ holds two small
// committed artificial meshes with their truths (and, when asked, a broken scan whose runs
// fail); exp.yaml sweeps one parameter over two values with the default chain.
#include <filesystem>
#include <string>

#include "test_support.h"

namespace dingdent::test {

inline void makeTinyExperiment(const std::filesystem::path& dir, bool with_broken_scan) {
  namespace fs = std::filesystem;
  fs::create_directories(dir / "scans");
  const fs::path chapter = sourceDir() / "scans" / "chapter";
  for (const char* name : {"artificial_flat_small_dent", "artificial_curved_small_dent"})
    for (const char* ext : {".ply", ".truth.json"})
      fs::copy_file(chapter / (std::string(name) + ext), dir / "scans" / (std::string(name) + ext));
  if (with_broken_scan) {
    writeTextFile(dir / "scans" / "broken.ply", "this is not a ply file\n");
    writeTextFile(dir / "scans" / "broken.truth.json",
                  R"({"deformations": [{"type": "dent", "center": [0, 0, 0], "radius_mm": 6, "depth_mm": 1}],
                      "operator": {"min_size_mm": 5, "max_size_mm": 25}})");
  }
  writeTextFile(dir / "exp.yaml", R"(
name: tiny
description: two tiny scans, two values of the analysis cell fraction
chains:
  - {name: default}
scan_sets:
  - {name: small, path: scans}
sweeps:
  - {parameter: analysis.octree.cell_fraction, values: [1.0, 0.8]}
)");
}

}  // namespace dingdent::test
