#include "corpus_sampler.h"

#include "corpus_draw.h"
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
using namespace corpus;  // the sampler's parts (corpus_draw.h)
namespace {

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
