#pragma once
// Reading scan specs from YAML. A file holds one scan (the scan's keys at top level) or
// several:
//   defaults: {...}           # merged under every scan (maps deep-merged, lists replaced)
//   scans:
//     - name: casing_panel
//       seed: 7
//       panel: {shape: flat, size_mm: [200, 150], ...}
//       features: [{type: crease, ...}, ...]
//       deformations: [{type: dent, profile: hammer, position: [x, y], diameter_mm: 20, depth_mm: 2.5}]
//       sampling: scanner     # or exact
//       scanner: {viewpoint: [0, 0, 600], spacing_mm: 1.4, noise_sigma_mm: 0.1, ...}
//       exact: {spacing_mm: 1.0, viewpoint: [0, 0, 1000]}
//       smoothing: {iterations: 5, lambda: 0.5}
//       output: {format: ply, mesh: false, normals: false}
//       operator: {min_size_mm: 10, max_size_mm: 40}
//       pose: {rotate_deg: [0, 0, 0], translate_mm: [0, 0, 0]}
//       vary:                 # optional: one scan per combination, named name_<label><value>
//         - {key: scanner.noise_sigma_mm, label: n, values: [0.02, 0.05, 0.1, 0.2]}
//         (lists or maps as values: give `names: [...]`, one per value, for the suffixes)
// or a corpus drawn from distributions (corpus_sampler.h, scans/corpus.yaml):
//   distributions: {seed: 1400, scenes: 200, split: {train: [1, 100], test: [101, 170], sealed: [171, 200]}, ...}
// Unknown keys are errors (a typo must not silently fall back to a default). docs/scans.md
// lists every key.
#include <string>
#include <vector>

#include "dingdent/synth/scene_spec.h"

namespace dingdent::synth {

// One scene as concrete YAML (defaults merged, variations expanded, corpus draws made),
// not yet realised: realising a scene loads its model, so a corpus of hundreds of scenes is
// realised one at a time.
struct SceneEntry {
  std::string name;
  std::string split;  // corpus scenes: train, test or sealed; empty otherwise
  std::string where;  // for messages: "<path>: scans[3]", "<path>: scene c0042"
  std::string yaml;
};

// A spec file's text. Throws dingdent::InputError("<path>", ...) when it cannot be read.
std::string readSpecFile(const std::string& path);

// The scenes of a spec file; with `splits` non-empty, only the scenes of those splits.
// Throws dingdent::InputError("<path>[: ...]", ...).
std::vector<SceneEntry> loadSceneEntries(const std::string& path, const std::vector<std::string>& splits = {});
std::vector<SceneEntry> parseSceneEntries(const std::string& yaml_text, const std::string& where,
                                          const std::vector<std::string>& splits = {});
SceneSpec realiseScene(const SceneEntry& entry);

// Throws dingdent::InputError("<path>[: scans[i].key]", ...).
std::vector<SceneSpec> loadSceneSpecs(const std::string& path);
// The same from YAML text; `where` names it in messages.
std::vector<SceneSpec> parseSceneSpecs(const std::string& yaml_text, const std::string& where);

}  // namespace dingdent::synth
