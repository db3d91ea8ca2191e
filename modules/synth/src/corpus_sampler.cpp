#include "corpus_sampler.h"

#include "feature_reader.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <set>

#include "dingdent/common/error.h"
#include "dingdent/common/log.h"
#include "dingdent/synth/model_height_field.h"
#include "dingdent/synth/npz_model.h"
#include "dingdent/synth/panel_surface.h"
#include "dingdent/synth/random.h"

namespace dingdent::synth {
namespace {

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

// ---------------------------------------------------------------- drawing helpers

double logUniform(Random& rng, Range r) { return r.lo <= 0.0 ? rng.uniform(r.lo, r.hi) : std::exp(rng.uniform(std::log(r.lo), std::log(r.hi))); }
int integerIn(Random& rng, Range r) { return static_cast<int>(r.lo) + static_cast<int>(rng.index(static_cast<std::uint64_t>(r.hi - r.lo + 1))); }
double round3(double v) { return std::round(v * 1000.0) / 1000.0; }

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

YAML::Node vec(std::initializer_list<double> v) {
  YAML::Node n(YAML::NodeType::Sequence);
  for (double x : v) n.push_back(round3(x));
  n.SetStyle(YAML::EmitterStyle::Flow);
  return n;
}

std::string band(double v, const std::vector<double>& edges, const std::vector<std::string>& names) {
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

// Regions of the car model's large body panels (car frame, mm: X along the car, front at -X,
// Y to the left, Z up): a crop centre is drawn in the box, seen along `outside`.
struct ModelRegion {
  const char* name;
  Eigen::Vector3d lo, hi, outside, up;
};

const std::vector<ModelRegion>& modelRegions() {
  static const std::vector<ModelRegion> regions{
      {"left_front_fender", {-1750, -1000, 500}, {-1050, -1000, 800}, {0, -1, 0}, {0, 0, 1}},
      {"right_front_fender", {-1750, 1000, 500}, {-1050, 1000, 800}, {0, 1, 0}, {0, 0, 1}},
      {"left_door", {-700, -1000, 450}, {500, -1000, 800}, {0, -1, 0}, {0, 0, 1}},
      {"right_door", {-700, 1000, 450}, {500, 1000, 800}, {0, 1, 0}, {0, 0, 1}},
      {"left_sill", {-700, -1000, 330}, {500, -1000, 430}, {0, -1, 0}, {0, 0, 1}},
      {"right_sill", {-700, 1000, 330}, {500, 1000, 430}, {0, 1, 0}, {0, 0, 1}},
      {"left_rear_quarter", {650, -1000, 550}, {1500, -1000, 850}, {0, -1, 0}, {0, 0, 1}},
      {"right_rear_quarter", {650, 1000, 550}, {1500, 1000, 850}, {0, 1, 0}, {0, 0, 1}},
      {"bonnet", {-1950, -450, 1000}, {-1250, 450, 1000}, {0, 0, 1}, {0, 1, 0}},
      {"roof", {-350, -350, 1200}, {450, 350, 1200}, {0, 0, 1}, {0, 1, 0}},
      {"engine_lid", {750, -350, 1100}, {1650, 350, 1100}, {0, 0, 1}, {0, 1, 0}},
      {"front_bumper", {-2250, -550, 300}, {-2250, 550, 550}, {-1, 0, 0}, {0, 0, 1}},
      {"rear_bumper", {2200, -550, 350}, {2200, 550, 650}, {1, 0, 0}, {0, 0, 1}},
  };
  return regions;
}

bool dataFileExists(const std::string& file) {
  std::error_code ec;
  return std::filesystem::is_regular_file(resolveDataFile(file), ec);
}

// The operator's range and the scanner; the crop shrinks (then the spacing grows) to keep
// the scan within the points budget.
void drawScanner(const CorpusKnobs& k, Random rng, Draft& d) {
  d.min_size = std::round(rng.uniform(k.min_size_mm.lo, k.min_size_mm.hi));
  d.max_size = std::round(rng.uniform(k.max_size_mm.lo, k.max_size_mm.hi));
  d.spacing = logUniform(rng, k.spacing_mm);
  d.noise = logUniform(rng, k.noise_mm);
  const double crop = logUniform(rng, k.crop_mm), aspect = rng.uniform(0.6, 1.0);
  d.size = {crop, crop * aspect};
  const double points = d.size.x() * d.size.y() / (d.spacing * d.spacing);
  if (points > k.points_budget) {
    const double shrink = std::max(std::sqrt(k.points_budget / points), 100.0 / d.size.x());
    d.size *= std::min(1.0, shrink);
    d.spacing = std::max(d.spacing, std::sqrt(d.size.x() * d.size.y() / k.points_budget));
  }
  YAML::Node s;
  const double distance = rng.uniform(450, 900), tilt = rng.uniform(0, 50) * M_PI / 180, azimuth = rng.uniform(0, 2 * M_PI);
  s["viewpoint"] = vec({distance * std::sin(tilt) * std::cos(azimuth), distance * std::sin(tilt) * std::sin(azimuth),
                        distance * std::cos(tilt)});
  s["look_at"] = vec({0, 0, 0});
  s["spacing_mm"] = std::max(0.001, std::round(d.spacing * 1e4) / 1e4);
  s["noise_sigma_mm"] = std::round(d.noise * 1e4) / 1e4;
  s["noise_incidence_gain"] = round3(rng.uniform(0.0, 1.0));
  const double dropout = rng.uniform(65, 76);
  s["dropout_deg"] = vec({dropout, std::min(89.0, dropout + 12)});
  const std::string ripple = pick<std::string>(rng, {{0.45, "none"}, {0.35, "fringe"}, {0.20, "stereo"}});
  if (ripple != "none") {
    const double amplitude = ripple == "fringe" ? logUniform(rng, {0.003, 0.05}) : rng.uniform(0.1, 2.0);
    s["ripple"]["amplitude_mm"] = std::round(amplitude * 1e4) / 1e4;
    s["ripple"]["wavelength_mm"] = round3(rng.uniform(20, 80));
    s["ripple"]["direction_deg"] = round3(rng.uniform(0, 180));
    d.ripple_rms = amplitude / std::sqrt(2.0);
  }
  s["holes"]["count"] = integerIn(rng, {0, 4});
  s["holes"]["radius_mm"] = vec({2, 10});
  s["holes"]["on_border"] = rng.chance(0.2);
  s["border"]["roughness_mm"] = round3(rng.uniform(0, 3));
  s["border"]["band_mm"] = round3(rng.uniform(0, 5));
  s["border"]["sigma_mm"] = round3(rng.uniform(0, 3) * d.noise);
  s["border"]["mixed_pixel_fraction"] = round3(rng.uniform(0, 0.1));
  s["outliers"]["count"] = integerIn(rng, {0, 40});
  s["outliers"]["distance_mm"] = vec({3, 30});
  d.scene["scanner"] = s;
  d.scene["operator"]["min_size_mm"] = d.min_size;
  d.scene["operator"]["max_size_mm"] = d.max_size;
  d.conditions["spacing"] = band(d.spacing, {0.3, 1.0, 2.0}, {"<0.3 mm", "0.3-1 mm", "1-2 mm", ">=2 mm"});
  d.conditions["noise"] = band(d.noise, {0.03, 0.1}, {"<0.03 mm", "0.03-0.1 mm", ">=0.1 mm"});
  d.conditions["ripple"] = ripple;
}

// A parametric panel: a base shape with waviness, a hem, and 0-4 design features.
void drawParametricSurface(Random rng, Draft& d) {
  const std::string shape = pick<std::string>(rng, {{1, "flat"}, {1, "cylinder"}, {1, "sphere"}, {1, "saddle"}, {1, "doubly"}});
  const double reach = 0.5 * d.size.norm();
  YAML::Node p;
  p["shape"] = shape;
  p["size_mm"] = vec({d.size.x(), d.size.y()});
  p["corner_radius_mm"] = round3(rng.uniform(0, 20));
  p["border_roll_mm"] = round3(rng.chance(0.5) ? rng.uniform(1, 6) : 0.0);
  if (shape == "cylinder" || shape == "sphere") {
    p["radius_mm"] = round3(std::max(1.5 * reach, rng.uniform(shape == "cylinder" ? 800 : 1500, 5000)));
    if (shape == "cylinder") p["axis"] = rng.chance(0.5) ? "x" : "y";
  } else if (shape == "saddle" || shape == "doubly") {
    p["radii_mm"] = vec({std::max(1.5 * reach, rng.uniform(1200, 6000)), std::max(1.5 * reach, rng.uniform(1200, 6000))});
  }
  if (rng.chance(0.5)) {
    p["waviness"]["amplitude_mm"] = round3(rng.uniform(0.02, 0.3));
    p["waviness"]["wavelength_mm"] = round3(rng.uniform(150, 500));
    p["waviness"]["direction_deg"] = round3(rng.uniform(0, 180));
  }
  d.scene["panel"] = p;
  d.conditions["surface"] = "parametric " + shape;
  d.conditions["source"] = "parametric";

  const Eigen::Vector2d half = 0.5 * d.size - Eigen::Vector2d(25, 25);
  const int count = integerIn(rng, {0, 4});
  YAML::Node features(YAML::NodeType::Sequence);
  for (int i = 0; i < count && half.minCoeff() > 10; ++i) {
    const std::string kind = pick<std::string>(
        rng, {{2, "sharp_line"}, {2, "soft_line"}, {1, "fold"}, {1, "step"}, {1, "handle"}, {1.5, "badge_seat"},
              {1, "louvres"}, {1, "hole"}, {1.5, "cut_line"}});
    const Eigen::Vector2d at(rng.uniform(-half.x(), half.x()), rng.uniform(-half.y(), half.y()));
    const double dir = rng.uniform(0, 180);
    auto feature = [&](const char* type) {
      YAML::Node f;
      f["type"] = type;
      return f;
    };
    if (kind == "sharp_line" || kind == "soft_line" || kind == "cut_line") {
      YAML::Node f = feature("crease");
      f["point"] = vec({at.x(), at.y()});
      f["direction_deg"] = round3(dir);
      const bool sharp = kind != "soft_line";
      const double sign = rng.chance(0.6) ? 1.0 : -1.0;
      f["height_mm"] = kind == "cut_line" ? -round3(rng.uniform(1, 3)) : sign * round3(rng.uniform(0.5, sharp ? 3.0 : 2.0));
      f["half_width_mm"] = round3(kind == "cut_line" ? rng.uniform(1.5, 3) : sharp ? rng.uniform(6, 20) : rng.uniform(20, 40));
      f["rounding_mm"] = round3(kind == "cut_line" ? 0.3 : sharp ? rng.uniform(0.3, 1.0) : rng.uniform(5, 15));
      features.push_back(f);
    } else if (kind == "fold") {
      YAML::Node f = feature("fold");
      f["point"] = vec({at.x(), at.y()});
      f["direction_deg"] = round3(dir);
      f["angle_deg"] = round3(rng.uniform(3, 10));
      f["rounding_mm"] = round3(rng.uniform(1, 4));
      features.push_back(f);
    } else if (kind == "step") {
      YAML::Node f = feature("step");
      f["point"] = vec({at.x(), at.y()});
      f["direction_deg"] = round3(dir);
      f["height_mm"] = round3(rng.uniform(2, 15));
      f["width_mm"] = round3(rng.uniform(3, 8));
      features.push_back(f);
    } else if (kind == "handle") {
      YAML::Node f = feature("handle");
      const double w = rng.uniform(120, 180), h = rng.uniform(40, 60);
      f["center"] = vec({at.x(), at.y()});
      f["orientation_deg"] = round3(rng.uniform(-10, 10));
      f["pocket_mm"] = vec({w, h});
      f["pocket_depth_mm"] = round3(rng.uniform(10, 18));
      f["corner_radius_mm"] = round3(rng.uniform(12, 20));
      f["wall_mm"] = round3(rng.uniform(3, 6));
      f["grip_mm"] = vec({w - 30, rng.uniform(18, 26)});
      f["grip_offset_mm"] = vec({0, rng.uniform(4, 10)});
      f["grip_height_mm"] = round3(rng.uniform(5, 9));
      features.push_back(f);
    } else if (kind == "badge_seat") {
      YAML::Node f = feature("emblem");
      const double w = rng.uniform(30, 80), h = rng.uniform(15, 40);
      f["center"] = vec({at.x(), at.y()});
      f["orientation_deg"] = round3(dir);
      f["size_mm"] = vec({w, h});
      f["depth_mm"] = round3(rng.uniform(0.5, 2));
      f["corner_radius_mm"] = round3(rng.uniform(2, 0.5 * h));
      f["wall_mm"] = round3(rng.uniform(1, 2));
      features.push_back(f);
    } else if (kind == "louvres") {
      // Raised slats side by side: emblems with a negative depth.
      const int slats = integerIn(rng, {3, 6});
      const double length = rng.uniform(40, 80), width = rng.uniform(4, 8), pitch = width + rng.uniform(6, 10);
      const double a = dir * M_PI / 180;
      const Eigen::Vector2d across(-std::sin(a), std::cos(a));
      for (int s = 0; s < slats; ++s) {
        YAML::Node f = feature("emblem");
        const Eigen::Vector2d c = at + (s - 0.5 * (slats - 1)) * pitch * across;
        f["center"] = vec({c.x(), c.y()});
        f["orientation_deg"] = round3(dir);
        f["size_mm"] = vec({length, width});
        f["depth_mm"] = -round3(rng.uniform(0.8, 2));
        f["corner_radius_mm"] = round3(0.45 * width);
        f["wall_mm"] = round3(1.5);
        features.push_back(f);
      }
    } else {  // hole
      YAML::Node f = feature("cutout");
      const double dia = rng.uniform(10, 40);
      f["center"] = vec({at.x(), at.y()});
      f["size_mm"] = vec({dia, dia});
      f["corner_radius_mm"] = round3(0.5 * dia);
      features.push_back(f);
    }
  }
  if (features.size()) d.scene["features"] = features;
}

// The drawing only asks where the crop has surface (coverage, the sheet's edges for placing
// defects): a 4 mm grid without smoothing answers that at a 64th of the fine field's cost.
ModelView coarseView(const CorpusKnobs& k) {
  ModelView view;
  view.file = k.model_file;
  view.grid_mm = 4.0;
  view.smoothing_mm = 0.0;
  return view;
}

// A crop of the car model: a region, a centre in it and a size; re-drawn while the crop
// holds too little surface. False when no good crop was found (the caller falls back).
bool drawModelSurface(const CorpusKnobs& k, Random rng, Draft& d) {
  for (int attempt = 0; attempt < 6; ++attempt) {
    const ModelRegion& region = modelRegions()[rng.index(modelRegions().size())];
    Eigen::Vector3d c;
    for (int i = 0; i < 3; ++i) c[i] = rng.uniform(region.lo[i], region.hi[i]);
    ModelView view = coarseView(k);
    view.outside = region.outside;
    view.up = region.up;
    view.center_mm = c;
    view.size_mm = d.size;
    try {
      const auto field = loadModelHeightField(view);
      if (field->stats().coverage < 0.7 || field->stats().max_slope_deg > 65.0) continue;
    } catch (const InputError&) {
      continue;  // a crop off the part
    }
    YAML::Node p;
    p["shape"] = "model";
    p["size_mm"] = vec({d.size.x(), d.size.y()});
    p["model"]["file"] = k.model_file;
    p["model"]["part"] = "body";
    p["model"]["outside"] = vec({region.outside.x(), region.outside.y(), region.outside.z()});
    p["model"]["up"] = vec({region.up.x(), region.up.y(), region.up.z()});
    p["model"]["center_mm"] = vec({c.x(), c.y(), c.z()});
    // The height grid need not be finer than half the scan's spacing (0.5 mm at least: the
    // model's own vertices sit on a 0.28 mm grid).
    p["model"]["grid_mm"] = round3(std::clamp(0.5 * d.spacing, 0.5, 1.5));
    d.scene["panel"] = p;
    // The sheet the defects are placed on: the crop as written (rounded), on the coarse grid.
    view.center_mm = {round3(c.x()), round3(c.y()), round3(c.z())};
    d.shape.type = ShapeType::Model;
    d.shape.model = loadModelHeightField(view);
    d.conditions["surface"] = std::string("model ") + region.name;
    d.conditions["source"] = "car model";
    return true;
  }
  return false;
}

// How far a point is from a design feature's visible extent (its line's influence, the
// pocket's or badge's rim), mm; negative on it.
double featureClearance(const DesignFeature& f, const Eigen::Vector2d& xy) {
  const double d = f.distanceTo(xy);
  switch (f.type) {
    case FeatureType::Crease: return d - f.half_width_mm;
    case FeatureType::Fold: return d - f.rounding_mm;
    case FeatureType::Step: return d - 0.5 * f.width_mm;
    case FeatureType::Handle: return std::min(d, std::abs(roundedRectDistance(xy - f.point - f.grip_offset_mm, f.grip_size_mm, 5.0)));
    default: return d;
  }
}

// Where the drawn sheet ends (its outline, its holes, where the model crop has no surface):
// what PanelSurface::edgeDistance says, without building the surface.
struct SheetEdges {
  PanelOutline outline;
  std::vector<DesignFeature> cutouts;
  ModelHeightField::ConstPtr model;
  double edgeDistance(const Eigen::Vector2d& xy) const {
    double d = -roundedRectDistance(xy, outline.size_mm, outline.corner_radius_mm);
    for (const DesignFeature& f : cutouts) d = std::min(d, f.cutoutDistance(xy));
    if (model) d = std::min(d, model->coverageDistance(xy));
    return d;
  }
};

struct Placed {
  Eigen::Vector2d at;
  double radius;
};

// The defects: count, type, profile, size against the operator's range, depth against the
// noise, and where (free, near a feature, at the border, in a pair, in a sparse patch).
void drawDefects(const CorpusKnobs& k, Random rng, Draft& d, const SheetEdges& sheet) {
  if (rng.chance(k.clean_share)) {
    d.conditions["defects"] = "clean";
    return;
  }
  d.conditions["defects"] = "defects";
  const int count = integerIn(rng, k.defects);
  const double noise_effective = std::sqrt(d.noise * d.noise + d.ripple_rms * d.ripple_rms);
  const Eigen::Vector2d half = 0.5 * d.size;
  std::vector<Placed> placed;
  YAML::Node list(YAML::NodeType::Sequence);
  YAML::Node patches(YAML::NodeType::Sequence);
  for (int i = 0; i < count; ++i) {
    const std::string profile = pick<std::string>(rng, {{0.3, "cosine"}, {0.22, "gaussian"}, {0.16, "flat"}, {0.16, "hammer"}, {0.16, "creased"}});
    const std::string size_class = pick<std::string>(rng, {{0.75, "in range"}, {0.125, "below range"}, {0.125, "above range"}});
    double diameter = size_class == "in range"      ? logUniform(rng, {d.min_size, d.max_size})
                      : size_class == "below range" ? rng.uniform(0.4, 0.9) * d.min_size
                                                    : rng.uniform(1.1, 1.6) * d.max_size;
    diameter = std::min(diameter, 0.45 * d.size.minCoeff());
    const double ratio = logUniform(rng, k.depth_to_noise);
    const double depth = std::max(0.005, std::min(ratio * noise_effective, 0.12 * diameter));
    const double ellipticity = rng.chance(0.3) ? rng.uniform(0.33, 0.9) : 1.0;
    const double radius = 0.5 * diameter;
    std::string placement = pick<std::string>(rng, {{0.4, "free"}, {0.3, "near feature"}, {0.12, "border"}, {0.1, "pair"}, {0.08, "sparse patch"}});
    if (placement == "near feature" && d.features.empty()) placement = "free";
    if (placement == "pair" && placed.empty()) placement = "free";
    bool ok = false;
    Eigen::Vector2d at;
    for (int attempt = 0; attempt < 80 && !ok; ++attempt) {
      if (placement == "pair") {
        const Placed& other = placed.back();
        const double a = rng.uniform(0, 2 * M_PI);
        at = other.at + (other.radius + radius + rng.uniform(5, 20)) * Eigen::Vector2d(std::cos(a), std::sin(a));
      } else {
        at = {rng.uniform(-half.x(), half.x()), rng.uniform(-half.y(), half.y())};
      }
      const double edge = sheet.edgeDistance(at);
      if (edge < 0.6 * radius) continue;
      if (placement == "border" && edge > radius + 15) continue;
      if (placement != "border" && edge < radius + 3) continue;
      double clearance = 1e9;
      for (const DesignFeature& f : d.features) clearance = std::min(clearance, featureClearance(f, at) - radius);
      if (clearance < 0.0) continue;
      if (placement == "near feature" && clearance > 40) continue;
      bool apart = true;
      for (const Placed& p : placed) apart = apart && (p.at - at).norm() >= p.radius + radius + (placement == "pair" ? 4.0 : 8.0);
      ok = apart;
    }
    if (!ok) continue;
    double clearance = 1e9;
    for (const DesignFeature& f : d.features) clearance = std::min(clearance, featureClearance(f, at) - radius);
    placed.push_back({at, radius});
    YAML::Node n;
    n["type"] = rng.chance(0.4) ? "ding" : "dent";
    n["profile"] = profile;
    n["position"] = vec({at.x(), at.y()});
    n["diameter_mm"] = round3(diameter);
    n["depth_mm"] = std::round(depth * 1e4) / 1e4;
    n["ellipticity"] = round3(ellipticity);
    n["orientation_deg"] = round3(rng.uniform(0, 180));
    if (profile == "hammer") n["rim"] = round3(rng.uniform(0.08, 0.25));
    YAML::Node c;
    c["profile"] = profile + (ellipticity < 1.0 ? " elliptical" : "");
    c["placement"] = placement;
    c["size"] = size_class;
    c["depth_to_noise"] = depthToNoiseLabel(ratio);
    c["feature_distance"] = d.conditions["source"].as<std::string>() == "car model" ? "model crop"
                            : d.features.empty()                                     ? "no feature"
                                                                                     : band(clearance, {10, 40}, {"<10 mm", "10-40 mm", ">=40 mm"});
    n["conditions"] = c;
    list.push_back(n);
    if (placement == "sparse patch") {
      YAML::Node patch;
      patch["center"] = vec({at.x(), at.y()});
      patch["radius_mm"] = round3(rng.uniform(1.2, 2.0) * radius);
      patches.push_back(patch);
    }
  }
  if (list.size()) d.scene["deformations"] = list;
  if (patches.size()) {
    // A region where the scanner keeps only a share of its points, over the defect.
    d.scene["scanner"]["density_patches"]["at"] = patches;
    d.scene["scanner"]["density_patches"]["keep_fraction"] = round3(rng.uniform(0.25, 0.5));
    d.conditions["sparse_patches"] = "yes";
  }
}

void drawBackgroundAndPasses(const CorpusKnobs& k, Random rng, Draft& d) {
  std::string background = "none";
  if (rng.chance(k.background_share)) {
    const bool wall = rng.chance(0.6), neighbour = !wall || rng.chance(0.4);
    if (wall) d.scene["background"]["wall_mm"] = round3(rng.uniform(50, 400));
    if (neighbour) {
      YAML::Node n;
      const char* sides[] = {"+x", "-x", "+y", "-y"};
      n["side"] = sides[rng.index(4)];
      n["gap_mm"] = round3(rng.uniform(3, 7));
      n["width_mm"] = round3(rng.uniform(30, 80));
      n["step_mm"] = round3(rng.uniform(-2, 2));
      d.scene["background"]["neighbour"] = n;
    }
    background = wall && neighbour ? "wall + neighbour" : wall ? "wall" : "neighbour";
    d.points_only = true;
  }
  d.conditions["background"] = background;
  if (rng.chance(k.two_pass_share)) {
    const double a = rng.uniform(0, 2 * M_PI), offset = rng.uniform(80, 200);
    d.scene["passes"]["count"] = 2;
    d.scene["passes"]["viewpoint_offset_mm"] = vec({offset * std::cos(a), offset * std::sin(a), 0});
    d.scene["passes"]["misregistration_mm"] = round3(rng.uniform(0.01, 0.05));
    d.scene["passes"]["misregistration_deg"] = round3(rng.uniform(0, 0.02));
    d.points_only = true;
    d.conditions["passes"] = "two";
  } else {
    d.conditions["passes"] = "one";
  }
}

void drawOutput(Random rng, Draft& d) {
  std::vector<std::pair<double, std::string>> formats{{0.35, "ply"}, {0.2, "pcd"}, {0.1, "xyz"}};
  if (!d.points_only) formats.insert(formats.end(), {{0.1, "pcd organised"}, {0.1, "ply mesh"}, {0.05, "obj"}, {0.05, "stl"}});
  const std::string format = pick(rng, formats);
  YAML::Node o;
  o["format"] = format.substr(0, 3);
  const bool mesh = format == "ply mesh" || format == "obj" || format == "stl";
  if (format == "ply mesh") o["mesh"] = true;
  if (format == "pcd organised") o["organised"] = true;
  if ((format == "ply" || format == "pcd") && rng.chance(0.3)) o["normals"] = true;
  const bool metres = rng.chance(0.2);
  if (metres) o["units"] = "m";
  const bool shuffled = !mesh && format != "pcd organised" && rng.chance(0.25);
  if (shuffled) o["shuffle"] = true;
  d.scene["output"] = o;
  d.conditions["format"] = format + (o["normals"] ? " + normals" : "");
  d.conditions["units"] = metres ? "m" : "mm";
  d.conditions["order"] = shuffled ? "shuffled" : "scan";
  // A random pose: the chain must not assume the panel faces +z.
  d.scene["pose"]["rotate_deg"] = vec({rng.uniform(-180, 180), rng.uniform(-90, 90), rng.uniform(-180, 180)});
  d.scene["pose"]["translate_mm"] = vec({rng.uniform(-800, 800), rng.uniform(-800, 800), rng.uniform(-800, 800)});
}

// A real stereo scan with defects pushed into it (real_scan_injection.h).
void drawRealScan(const CorpusKnobs& k, Random rng, Draft& d) {
  YAML::Node r;
  r["file"] = k.real_file;
  r["count"] = integerIn(rng, {1, 4});
  r["organised"] = rng.chance(0.5);
  r["units"] = rng.chance(0.5) ? "m" : "mm";
  d.scene["real_scan"] = r;
  d.conditions["source"] = "real stereo scan";
  d.conditions["surface"] = "real table";
  d.conditions["format"] = r["organised"].as<bool>() ? "pcd organised" : "pcd";
  d.conditions["units"] = r["units"].as<std::string>();
  d.conditions["background"] = "table scene";
  d.conditions["ripple"] = "real";
  d.conditions["spacing"] = "0.3-1 mm";
  d.conditions["noise"] = ">=0.1 mm";
  d.conditions["defects"] = "defects";
}

// Scene k: every dimension from its own stream of seed + k, so that a change to how one
// dimension is drawn leaves the others as they were.
std::optional<CorpusScene> drawScene(const CorpusKnobs& k, int number, bool have_model, bool have_real, int& skipped) {
  const std::uint64_t seed = k.seed + static_cast<std::uint64_t>(number);
  Random root(seed);
  Draft d;
  char name[16];
  std::snprintf(name, sizeof name, "c%04d", number);
  d.scene["name"] = name;
  d.scene["seed"] = seed;
  d.scene["split"] = splitOf(k, number);
  const double kind = root.fork(1).uniform();
  if (kind < k.real_share) {
    if (!have_real) return ++skipped, std::nullopt;
    drawRealScan(k, root.fork(2), d);
  } else {
    drawScanner(k, root.fork(3), d);
    const bool model = kind < k.real_share + k.model_share;
    if (model && !have_model) return ++skipped, std::nullopt;
    if (!model || !drawModelSurface(k, root.fork(4), d)) drawParametricSurface(root.fork(5), d);
    // The sheet as drawn, to place the defects on it: its outline, and its features read
    // back from the YAML by the loader's own reader.
    d.outline.size_mm = d.size;
    const YAML::Node p = d.scene["panel"];
    d.outline.corner_radius_mm = p["corner_radius_mm"] ? p["corner_radius_mm"].as<double>() : 0.0;
    const YAML::Node features = d.scene["features"];
    for (std::size_t i = 0; i < features.size(); ++i) d.features.push_back(featureFromYaml(features[i], name));
    SheetEdges sheet{d.outline, {}, d.shape.model};
    for (const DesignFeature& f : d.features)
      if (f.type == FeatureType::Cutout) sheet.cutouts.push_back(f);
    drawBackgroundAndPasses(k, root.fork(6), d);
    drawDefects(k, root.fork(7), d, sheet);
    drawOutput(root.fork(8), d);
    d.conditions["features"] = d.conditions["source"].as<std::string>() == "car model" ? "car's own"
                               : band(static_cast<double>(d.features.size()), {1, 3}, {"none", "1-2", "3+"});
  }
  d.scene["conditions"] = d.conditions;
  YAML::Node drawn = YAML::Clone(d.scene);
  drawn.remove("conditions");
  d.scene["drawn"] = drawn;
  return CorpusScene{name, d.scene};
}

}  // namespace

std::string depthToNoiseLabel(double ratio) { return band(ratio, {5, 10, 20}, {"3-5x", "5-10x", "10-20x", ">=20x"}); }

std::vector<CorpusScene> drawCorpus(const YAML::Node& distributions, const std::string& where, const std::vector<std::string>& splits) {
  const CorpusKnobs k = readKnobs(distributions, where);
  const std::set<std::string> wanted(splits.begin(), splits.end());
  const bool have_model = dataFileExists(k.model_file), have_real = dataFileExists(k.real_file);
  std::vector<CorpusScene> scenes;
  int skipped = 0;
  for (int number = 1; number <= k.scenes; ++number) {
    const std::string split = splitOf(k, number);
    if (split.empty() || (!wanted.empty() && !wanted.count(split))) continue;
    if (auto scene = drawScene(k, number, have_model, have_real, skipped)) scenes.push_back(std::move(*scene));
  }
  if (skipped > 0)
    log::warn(where + ": " + std::to_string(skipped) + " corpus scene(s) left out: they need " +
              (!have_model ? resolveDataFile(k.model_file).string() : std::string()) +
              (!have_model && !have_real ? " and " : "") + (!have_real ? resolveDataFile(k.real_file).string() : std::string()) +
              ", which is not there");
  return scenes;
}

}  // namespace dingdent::synth
