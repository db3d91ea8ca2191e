#pragma once
// One scan through one chain, as `dingdent run` does it: read, orient, run, write the
// output folder atomically (a temporary folder renamed at the end, so a failed run leaves
// nothing half-written). Used by run, evaluate-suite, batch and experiments alike.
#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace dingdent::pipeline {

struct ScanRunOptions {
  std::string input;
  std::optional<std::string> config_path;  // empty: the built-in default chain
  std::optional<std::string> output_dir;   // empty: out/<input stem>
  std::optional<Eigen::Vector3f> viewpoint;
  double min_size_mm = 5.0;
  double max_size_mm = 50.0;
  double unit_scale = 1.0;                 // 1000 for --units m
  // --units was given (units_name: its value). Otherwise the units a PLY or PCD header
  // states (io/stated_units.h) are used, and unit_scale only when it states none.
  bool units_given = false;
  std::string units_name = "mm";
  std::vector<std::string> overrides;      // "stage.key=value"
  // --panel: a point on the panel; sets the seed of every filters.panel stage (the chain
  // must have one).
  std::optional<Eigen::Vector3f> panel_seed;
  // --max-memory: a scan whose estimated peak (memory_estimate.h) exceeds this is refused
  // before any stage runs. 0: no limit.
  std::uint64_t max_memory_bytes = 0;
};

struct ScanRunResult {
  nlohmann::json report;
  std::filesystem::path output_dir;
};

ScanRunResult runScan(const ScanRunOptions& options);

// The default output folder for an input: out/<stem>.
std::filesystem::path defaultOutputDir(const std::string& input);

// config/default.yaml, compiled into the binary.
const std::string& defaultChainYaml();

// Checks the operator's size range: both positive and finite, min <= max. Throws InputError.
void checkSizeRange(double min_size_mm, double max_size_mm);

}  // namespace dingdent::pipeline
