#pragma once
// The evaluation corpus: scenes drawn from distributions instead of written one by one
// (scans/corpus.yaml, `distributions:`; docs/scans.md lists the keys). Scene k (1-based) is
// drawn from its own seed, seed + k, so adding scenes or changing the split never changes a
// scene that already exists, and the split is a fixed range of scene numbers: a scene never
// moves between train, test and sealed. Each drawn scene is an ordinary scene spec (YAML),
// realised by the same loader as hand-written ones, and carries its split, its condition
// labels (for the per-condition tables of evaluate-suite) and what was drawn (into the
// truth file).
//
// What is drawn, and why each dimension is there: docs/scans.md ("The corpus").
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <string>
#include <vector>

namespace dingdent::synth {

struct CorpusScene {
  std::string name;  // c0001, c0002, ...
  YAML::Node node;   // a plain scene spec (or a real-scan scene, `real_scan:`), with its split
};

// Draws every scene of `distributions` (the YAML map under that key) whose split is in
// `splits` (empty: all). Throws InputError("<where>.key", ...) on a malformed spec. Model
// scenes need the car model and real-scan scenes the stereo scan (../shared/data, or
// $DINGDENT_DATA_DIR); without them those scenes are left out (never replaced by others, so
// a scene number always means the same scene) and one warning says how many.
std::vector<CorpusScene> drawCorpus(const YAML::Node& distributions, const std::string& where,
                                    const std::vector<std::string>& splits);

// The label of a defect's depth against the noise: "3-5x", "5-10x", "10-20x", ">=20x" (also
// for the defects pushed into a real scan, whose noise is only known once it is read).
std::string depthToNoiseLabel(double ratio);

}  // namespace dingdent::synth
