// The corpus spec's knobs: the `distributions:` map read and checked.
#include <cmath>
#include <map>
#include <string>

#include "corpus_draw.h"
#include "dingdent/common/error.h"

namespace dingdent::synth::corpus {
namespace {

Range readRange(const YAML::Node& n, const std::string& where) {
  if (!n.IsSequence() || n.size() != 2) throw InputError(where, "expected [low, high]");
  Range r{};
  try {
    r = {n[0].as<double>(), n[1].as<double>()};
  } catch (const YAML::Exception&) {
    throw InputError(where, "expected [low, high] numbers");
  }
  if (!(r.lo <= r.hi) || !std::isfinite(r.lo) || !std::isfinite(r.hi)) throw InputError(where, "needs low <= high");
  return r;
}

double readShare(const YAML::Node& n, const std::string& where) {
  double v = 0.0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    throw InputError(where, "expected a share in [0, 1]");
  }
  if (!(v >= 0.0 && v <= 1.0)) throw InputError(where, "expected a share in [0, 1]");
  return v;
}

}  // namespace

CorpusKnobs readKnobs(const YAML::Node& d, const std::string& where) {
  if (!d.IsMap()) throw InputError(where, "distributions: expected a map");
  CorpusKnobs k;
  const std::map<std::string, Range*> ranges{{"spacing_mm", &k.spacing_mm}, {"noise_sigma_mm", &k.noise_mm},
                                             {"crop_mm", &k.crop_mm}, {"defects_per_scene", &k.defects},
                                             {"depth_to_noise", &k.depth_to_noise}, {"min_size_mm", &k.min_size_mm},
                                             {"max_size_mm", &k.max_size_mm}};
  const std::map<std::string, double*> shares{{"clean_share", &k.clean_share}, {"model_share", &k.model_share},
                                              {"real_share", &k.real_share}, {"background_share", &k.background_share},
                                              {"two_pass_share", &k.two_pass_share}};
  for (const auto& kv : d) {
    const std::string key = kv.first.as<std::string>();
    const std::string w = where + ": distributions." + key;
    try {
      if (ranges.count(key)) *ranges.at(key) = readRange(kv.second, w);
      else if (shares.count(key)) *shares.at(key) = readShare(kv.second, w);
      else if (key == "seed") k.seed = kv.second.as<std::uint64_t>();
      else if (key == "scenes") k.scenes = kv.second.as<int>();
      else if (key == "points_budget") k.points_budget = kv.second.as<double>();
      else if (key == "model_file") k.model_file = kv.second.as<std::string>();
      else if (key == "real_file") k.real_file = kv.second.as<std::string>();
      else if (key == "split") {
        const YAML::Node s = kv.second;
        if (!s.IsMap()) throw InputError(w, "expected {train: [first, last], test: [...], sealed: [...]}");
        for (const auto& part : s) {
          const std::string name = part.first.as<std::string>();
          Range* r = name == "train" ? &k.train : name == "test" ? &k.test : name == "sealed" ? &k.sealed : nullptr;
          if (!r) throw InputError(w + "." + name, "unknown split (train, test, sealed)");
          *r = readRange(part.second, w + "." + name);
        }
      } else {
        throw InputError(w, "unknown key (seed, scenes, split, points_budget, *_share, spacing_mm, noise_sigma_mm, "
                            "crop_mm, defects_per_scene, depth_to_noise, min_size_mm, max_size_mm, model_file, real_file)");
      }
    } catch (const YAML::Exception&) {
      throw InputError(w, "wrong type of value");
    }
  }
  if (k.scenes < 1 || k.scenes > 100000) throw InputError(where + ": distributions.scenes", "expected 1 to 100000");
  if (!(k.points_budget >= 1e4)) throw InputError(where + ": distributions.points_budget", "expected at least 10000");
  if (k.spacing_mm.lo <= 0.0 || k.noise_mm.lo < 0.0) throw InputError(where + ": distributions", "spacing must be positive, noise not negative");
  if (k.defects.lo < 0 || k.depth_to_noise.lo <= 0.0) throw InputError(where + ": distributions", "defect counts and depth ratios must be positive");
  const Range* order[] = {&k.train, &k.test, &k.sealed};
  for (int i = 0; i < 2; ++i)
    if (order[i]->hi >= order[i + 1]->lo) throw InputError(where + ": distributions.split", "the splits' ranges must follow each other without overlap");
  return k;
}

std::string splitOf(const CorpusKnobs& k, int number) {
  if (number >= k.train.lo && number <= k.train.hi) return "train";
  if (number >= k.test.lo && number <= k.test.hi) return "test";
  if (number >= k.sealed.lo && number <= k.sealed.hi) return "sealed";
  return "";
}

}  // namespace dingdent::synth::corpus
