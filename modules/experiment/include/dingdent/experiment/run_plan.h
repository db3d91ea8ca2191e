#pragma once
// An experiment expanded into runs: every chain x scan set x sweep point x scan of the set.
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "dingdent/experiment/experiment_spec.h"

namespace dingdent::experiment {

struct PlannedScan {
  std::string name;                 // NAME of NAME.truth.json
  std::filesystem::path truth;
  std::filesystem::path scan;       // empty when no scan file sits beside the truth (the run fails)
};

struct SweepPoint {
  std::string sweep;   // the sweep's name; empty for the base point
  std::string label;   // "analysis.octree.level=5", "threshold_bin=auto+50", or "base"
  std::string folder;  // label as a folder name
  std::vector<std::pair<std::string, std::string>> values;  // parameter -> value text
  std::vector<std::string> offset_from;                     // per value: "" or stage:key
  std::vector<std::pair<double, double>> clamp;              // per value: the offset's clamp range
  std::vector<std::string> set;                              // the sweep's extra overrides
  std::optional<double> x;  // one numeric axis: its value (the offset, for offset sweeps)
  bool needsBase() const;
};

struct PlannedRun {
  std::size_t chain = 0, scan_set = 0, point = 0;
  PlannedScan scan;
  std::filesystem::path dir;            // the run's output folder
  std::optional<std::size_t> base_run;  // index of the base run, for offset sweeps
};

struct RunPlan {
  std::vector<SweepPoint> points;                // the base point first when present
  std::vector<std::vector<PlannedScan>> scans;   // per scan set
  std::vector<std::string> parameters;           // every swept parameter, in order of appearance
  std::vector<PlannedRun> runs;                  // chain-major, then point, set, scan
};

// NAME.truth.json files of a set: a path that is a folder gives all of them, otherwise its
// last component is a glob (*, ?, [..]) on NAME. Sorted by name, duplicates dropped. Throws
// InputError when a path matches nothing.
std::vector<PlannedScan> findScans(const ScanSetSpec& set);

// Without sweeps there is one point, "base". With an offset sweep the base point is added
// (its runs give the values the offsets apply to).
RunPlan planExperiment(const ExperimentSpec& spec, const std::filesystem::path& output_dir);

}  // namespace dingdent::experiment
