#include "dingdent/synth/corpus_redraw.h"

#include <yaml-cpp/yaml.h>

#include "dingdent/common/error.h"
#include "dingdent/io/yaml_source.h"

namespace dingdent::synth {
namespace {

// A scalar of the distributions as a whole number, or the InputError naming it.
long long wholeNumber(const YAML::Node& d, const char* key, const std::string& where) {
  const YAML::Node n = d[key];
  if (!n || !n.IsScalar()) throw InputError(where + ": distributions." + key, "a redraw needs it (a whole number)");
  try {
    return n.as<long long>();
  } catch (const YAML::Exception&) {
    throw InputError(where + ": distributions." + key, "'" + n.Scalar() + "' is not a whole number");
  }
}

}  // namespace

std::vector<SceneEntry> parseRedrawnCorpus(const std::string& yaml_text, const std::string& where, const CorpusRedraw& redraw) {
  YAML::Node root = io::parseYamlTextForKeyPaths(yaml_text, where);
  if (!root || !root.IsMap() || !root["distributions"] || !root["distributions"].IsMap())
    throw InputError(where, "--redraw needs a corpus spec (a distributions map), like scans/corpus.yaml");
  YAML::Node d = root["distributions"];
  const long long own_seed = wholeNumber(d, "seed", where), own_scenes = wholeNumber(d, "scenes", where);
  const long long scenes = redraw.scenes > 0 ? redraw.scenes : own_scenes;
  const long long seed = static_cast<long long>(redraw.seed);
  // Scene k is drawn from seed + k: the two ranges of seeds must not meet.
  if (seed + 1 <= own_seed + own_scenes && own_seed + 1 <= seed + scenes)
    throw InputError("--redraw", "seed " + std::to_string(seed) + " draws scenes from seeds " + std::to_string(seed + 1) + "-" +
                                     std::to_string(seed + scenes) + ", which meet the corpus's own (" + std::to_string(own_seed + 1) +
                                     "-" + std::to_string(own_seed + own_scenes) + "): it would remake its test and sealed scenes as train");
  d["seed"] = seed;
  d["scenes"] = scenes + 2;  // the two one-scene splits below are never drawn
  YAML::Node split;
  split["train"] = std::vector<long long>{1, scenes};
  split["test"] = std::vector<long long>{scenes + 1, scenes + 1};
  split["sealed"] = std::vector<long long>{scenes + 2, scenes + 2};
  d["split"] = split;
  YAML::Emitter out;
  out << root;
  return parseSceneEntries(out.c_str(), where, {"train"});
}

std::vector<SceneEntry> loadRedrawnCorpus(const std::string& path, const CorpusRedraw& redraw) {
  return parseRedrawnCorpus(readSpecFile(path), path, redraw);
}

}  // namespace dingdent::synth
