#pragma once
// The corpus sampler's parts (corpus_sampler.cpp draws a scene from them): the spec's knobs
// (corpus_knobs.cpp), the scene being drawn and small drawing helpers, and the panel
// surfaces, parametric or cropped from the car model (corpus_surfaces.cpp). Internal to
// modules/synth.
#include <yaml-cpp/yaml.h>

#include <Eigen/Core>

#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <string>
#include <utility>
#include <vector>

#include "dingdent/synth/design_feature.h"
#include "dingdent/synth/panel_surface.h"
#include "dingdent/synth/random.h"

namespace dingdent::synth::corpus {

// ---------------------------------------------------------------- the spec's knobs

struct Range {
  double lo, hi;
};

struct CorpusKnobs {
  std::uint64_t seed = 1400;
  int scenes = 200;
  Range train{1, 100}, test{101, 170}, sealed{171, 200};
  double points_budget = 1.2e6;
  double clean_share = 0.25, model_share = 0.45, real_share = 0.06;
  double background_share = 0.2, two_pass_share = 0.15;
  Range spacing_mm{0.1, 4.0}, noise_mm{0.01, 0.3}, crop_mm{150, 700};
  Range defects{1, 6}, depth_to_noise{3, 50};
  Range min_size_mm{5, 15}, max_size_mm{30, 60};
  std::string model_file = "ferrari_parts.npz";
  std::string real_file = "table_scene_mug_stereo_textured.pcd";
};

// The knobs of a `distributions:` map (defaults for the keys it leaves out); InputError at
// "<where>.key" for a bad value.
CorpusKnobs readKnobs(const YAML::Node& d, const std::string& where);
// "train", "test", "sealed" or "" (scene `number` in none of the split's ranges).
std::string splitOf(const CorpusKnobs& k, int number);

// ---------------------------------------------------------------- drawing helpers

inline double logUniform(Random& rng, Range r) { return r.lo <= 0.0 ? rng.uniform(r.lo, r.hi) : std::exp(rng.uniform(std::log(r.lo), std::log(r.hi))); }
inline int integerIn(Random& rng, Range r) { return static_cast<int>(r.lo) + static_cast<int>(rng.index(static_cast<std::uint64_t>(r.hi - r.lo + 1))); }
inline double round3(double v) { return std::round(v * 1000.0) / 1000.0; }

template <typename T>
const T& pick(Random& rng, const std::vector<std::pair<double, T>>& weighted) {
  double total = 0.0;
  for (const auto& w : weighted) total += w.first;
  double u = rng.uniform() * total;
  for (const auto& w : weighted) {
    if (u < w.first) return w.second;
    u -= w.first;
  }
  return weighted.back().second;
}

inline YAML::Node vec(std::initializer_list<double> v) {
  YAML::Node n(YAML::NodeType::Sequence);
  for (double x : v) n.push_back(round3(x));
  n.SetStyle(YAML::EmitterStyle::Flow);
  return n;
}

inline std::string band(double v, const std::vector<double>& edges, const std::vector<std::string>& names) {
  for (std::size_t i = 0; i < edges.size(); ++i)
    if (v < edges[i]) return names[i];
  return names.back();
}

// ---------------------------------------------------------------- the scene being drawn

struct Draft {
  YAML::Node scene;
  YAML::Node conditions;
  double spacing = 1.0, noise = 0.05, ripple_rms = 0.0;
  Eigen::Vector2d size{300, 200};
  double min_size = 8, max_size = 50;
  std::vector<DesignFeature> features;
  PanelShape shape;
  PanelOutline outline;
  bool points_only = false;  // two passes or a background: no mesh, no organised grid
};

// Whether the data file (resolveDataFile) is there.
bool dataFileExists(const std::string& file);
// A parametric panel: a base shape with waviness, a hem, and 0-4 design features.
void drawParametricSurface(Random rng, Draft& d);
// A crop of the car model: a region, a centre in it and a size; re-drawn while the crop
// holds too little surface. False when no good crop was found (the caller falls back).
bool drawModelSurface(const CorpusKnobs& k, Random rng, Draft& d);

}  // namespace dingdent::synth::corpus
