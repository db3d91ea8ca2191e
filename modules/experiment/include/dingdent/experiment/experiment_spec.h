#pragma once
// An experiment file (YAML): which chains, on which scan sets, under which parameter sweeps.
//
//   name: threshold_sensitivity
//   description: one line
//   chains:                                  # at least one
//     - name: s                              # no config: the built-in default chain
//       set: [analysis.octree.metric=s]      # --set overrides (a list, or a map key: value)
//     - name: point_count
//       config: ../default.yaml              # relative to this file
//       replace: {classification.weighted: classification.point_count}   # swap a stage's type
//       remove: [classification.bounds]      # drop stages (by type or tag)
//       keep_writers: false                  # writers.* are dropped unless true (default)
//   scan_sets:                               # at least one
//     - {name: chapter, path: ../../scans/chapter}                   # every NAME.truth.json there
//     - {name: n0p02, path: "../../build/scans/sweep/sweep_dent25_n0p02_*", x: 25}   # a glob on NAME
//   sweeps:                                  # optional; each is one parameter or a grid
//     - parameter: analysis.octree.level
//       values: [4, 5, 6]                    # or range: [from, to, step]
//     - name: bins
//       set: [analysis.octree.threshold=bin] # extra overrides for every point of this sweep
//       grid:
//         - {parameter: analysis.octree.threshold_bin, values: [-50, 0, 50],
//            offset_from: "analysis.octree:threshold.bin",   # value = the base run's report value + offset
//            clamp: [1, 257]}                                # keep the resolved value in range
//   plot: {x_label: "depth / noise"}         # optional axis title
//   notes: |                                 # optional markdown, copied into results.md
//     ...
//
// Relative paths are resolved against the experiment file's folder. Unknown keys are errors.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace dingdent::experiment {

struct ChainSpec {
  std::string name;
  std::filesystem::path config;  // empty: the built-in default chain
  std::vector<std::string> set;  // "stage.key=value"
  std::vector<std::pair<std::string, std::string>> replace;  // stage type or tag -> new type
  std::vector<std::string> remove;                           // stage types or tags
  bool keep_writers = false;
};

struct ScanSetSpec {
  std::string name;
  std::vector<std::filesystem::path> paths;  // folders, or folder/GLOB (matched against NAME)
  std::optional<double> x;                   // the set's value on a plot's x axis
};

struct SweepAxis {
  std::string parameter;            // "stage.key"
  std::vector<std::string> values;  // YAML scalars as text
  // "stage-name:dotted.key": the value given is an offset to that number in the report of
  // the same chain's run without this sweep (the base run), e.g. the auto threshold bin.
  std::string offset_from;
  // Offset sweeps: the resolved value is clamped to [clamp_min, clamp_max] (`clamp: [a, b]`).
  std::optional<double> clamp_min, clamp_max;
};

struct SweepSpec {
  std::string name;
  std::vector<SweepAxis> axes;   // one: a plain sweep; several: their grid
  std::vector<std::string> set;  // extra overrides at every point of the sweep
};

struct ExperimentSpec {
  std::string name;
  std::string description;
  std::string notes;
  std::filesystem::path file;
  std::vector<ChainSpec> chains;
  std::vector<ScanSetSpec> scan_sets;
  std::vector<SweepSpec> sweeps;
  std::string plot_x_label;
  double tolerance_mm = 2.0;
};

// Throws dingdent::InputError("file[:line:column]", problem).
ExperimentSpec loadExperimentFile(const std::filesystem::path& file);
ExperimentSpec parseExperiment(const std::string& yaml, const std::filesystem::path& file);

// "a-b_c.d": letters, digits, '.', '_', '-' kept, everything else '_' (for folder names).
std::string safeName(const std::string& text);

}  // namespace dingdent::experiment
