// The corpus's panel surfaces: parametric ones, and crops of the car model.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "corpus_draw.h"
#include "dingdent/common/error.h"
#include "dingdent/synth/model_height_field.h"
#include "dingdent/synth/npz_model.h"

namespace dingdent::synth::corpus {
namespace {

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

// The drawing only asks where the crop has surface (coverage, the sheet's edges for placing
// defects): a 4 mm grid without smoothing answers that at a 64th of the fine field's cost.
ModelView coarseView(const CorpusKnobs& k) {
  ModelView view;
  view.file = k.model_file;
  view.grid_mm = 4.0;
  view.smoothing_mm = 0.0;
  return view;
}

}  // namespace

bool dataFileExists(const std::string& file) {
  std::error_code ec;
  return std::filesystem::is_regular_file(resolveDataFile(file), ec);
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

}  // namespace dingdent::synth::corpus
