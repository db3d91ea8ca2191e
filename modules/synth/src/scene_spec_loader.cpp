#include "dingdent/synth/scene_spec_loader.h"

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "corpus_sampler.h"
#include "feature_reader.h"
#include "scene_spec_reader.h"
#include "dingdent/common/error.h"
#include "dingdent/io/yaml_source.h"
#include "dingdent/synth/model_height_field.h"

namespace dingdent::synth {
namespace {

using detail::Reader;

// A YAML tree as JSON text: scalars become numbers or booleans where they read as such.
nlohmann::json yamlToJson(const YAML::Node& node) {
  if (node.IsMap()) {
    nlohmann::json out = nlohmann::json::object();
    for (const auto& kv : node) out[kv.first.as<std::string>()] = yamlToJson(kv.second);
    return out;
  }
  if (node.IsSequence()) {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& item : node) out.push_back(yamlToJson(item));
    return out;
  }
  if (!node.IsScalar()) return nullptr;
  const std::string text = node.Scalar();
  if (node.Tag() != "!") {  // quoted scalars stay strings
    long long i = 0;
    double d = 0.0;
    bool b = false;
    if (YAML::convert<long long>::decode(node, i)) return i;
    if (YAML::convert<double>::decode(node, d)) return d;
    if (YAML::convert<bool>::decode(node, b)) return b;
  }
  return text;
}

std::string yamlToJsonText(const YAML::Node& node) { return yamlToJson(node).dump(); }

void requirePositive(double v, const std::string& where) {
  if (!(v > 0.0)) throw InputError(where, "must be positive");
}

// A sinusoid across a direction: the panel's waviness, the scanner's ripple. The wavelength
// keeps its default when not given; amplitude and direction default to 0.
void readWave(const Reader& w, double& amplitude_mm, double& wavelength_mm, double& direction_deg) {
  w.allow({"amplitude_mm", "wavelength_mm", "direction_deg"});
  amplitude_mm = w.number("amplitude_mm", 0.0);
  wavelength_mm = w.number("wavelength_mm", wavelength_mm);
  direction_deg = w.number("direction_deg", 0.0);
  requirePositive(wavelength_mm, w.where() + ".wavelength_mm");
}

PanelShape readShape(const Reader& r, PanelOutline& outline) {
  r.allow({"shape", "radius_mm", "axis", "radii_mm", "size_mm", "corner_radius_mm", "border_roll_mm", "model", "waviness"});
  PanelShape shape;
  try {
    shape.type = parseShapeType(r.text("shape", "flat"));
  } catch (const std::invalid_argument& e) {
    throw InputError(r.where() + ".shape", e.what());
  }
  shape.radius_mm = r.number("radius_mm", shape.radius_mm);
  const std::string axis = r.text("axis", "y");
  if (axis != "x" && axis != "y") throw InputError(r.where() + ".axis", "expected x or y");
  shape.axis = axis[0];
  shape.saddle_radii_mm = r.vec2("radii_mm", shape.saddle_radii_mm);
  if (r.has("waviness"))
    readWave(r.child("waviness"), shape.waviness_amplitude_mm, shape.waviness_wavelength_mm, shape.waviness_direction_deg);
  outline.size_mm = r.vec2("size_mm", outline.size_mm);
  outline.corner_radius_mm = r.number("corner_radius_mm", 0.0);
  outline.border_roll_mm = r.number("border_roll_mm", 0.0);
  requirePositive(outline.size_mm.x(), r.where() + ".size_mm");
  requirePositive(outline.size_mm.y(), r.where() + ".size_mm");
  if (shape.type == ShapeType::Model) {
    if (!r.has("model")) throw InputError(r.where() + ".model", "shape: model needs model: {file, center_mm, ...}");
    const Reader m = r.child("model");
    m.allow({"file", "part", "outside", "up", "center_mm", "grid_mm", "smoothing_mm"});
    ModelView view;
    view.file = m.text("file", "");
    if (view.file.empty()) throw InputError(m.where() + ".file", "missing the model file");
    if (!m.has("center_mm")) throw InputError(m.where() + ".center_mm", "missing the crop centre [x, y, z] (model frame, mm)");
    view.part = m.text("part", view.part);
    view.outside = m.vec3("outside", view.outside);
    view.up = m.vec3("up", view.up);
    view.center_mm = m.vec3("center_mm", view.center_mm);
    view.size_mm = outline.size_mm;
    view.grid_mm = m.number("grid_mm", view.grid_mm);
    view.smoothing_mm = m.number("smoothing_mm", view.smoothing_mm);
    requirePositive(view.grid_mm, m.where() + ".grid_mm");
    if (view.smoothing_mm < 0.0) throw InputError(m.where() + ".smoothing_mm", "must not be negative");
    shape.model = loadModelHeightField(view);
  } else if (r.has("model")) {
    throw InputError(r.where() + ".model", "only for shape: model");
  }
  return shape;
}

DesignFeature readFeature(const Reader& r) {
  DesignFeature f;
  try {
    f.type = parseFeatureType(r.text("type", ""));
  } catch (const std::invalid_argument& e) {
    throw InputError(r.where() + ".type", e.what());
  }
  switch (f.type) {
    case FeatureType::Crease:
      r.allow({"type", "point", "direction_deg", "height_mm", "half_width_mm", "rounding_mm"});
      break;
    case FeatureType::Fold:
      r.allow({"type", "point", "direction_deg", "angle_deg", "rounding_mm"});
      break;
    case FeatureType::Step:
      r.allow({"type", "point", "direction_deg", "height_mm", "width_mm"});
      break;
    case FeatureType::Handle:
      r.allow({"type", "center", "orientation_deg", "pocket_mm", "pocket_depth_mm", "corner_radius_mm", "wall_mm",
               "grip_mm", "grip_offset_mm", "grip_height_mm"});
      break;
    case FeatureType::Emblem:
      r.allow({"type", "center", "orientation_deg", "size_mm", "depth_mm", "corner_radius_mm", "wall_mm"});
      break;
    case FeatureType::Cutout:
      r.allow({"type", "center", "orientation_deg", "size_mm", "corner_radius_mm"});
      break;
  }
  f.point = r.has("point") ? r.vec2("point", f.point) : r.vec2("center", f.point);
  f.direction_deg = r.has("direction_deg") ? r.number("direction_deg", 0.0) : r.number("orientation_deg", 0.0);
  f.height_mm = r.number("height_mm", f.height_mm);
  f.half_width_mm = r.number("half_width_mm", f.half_width_mm);
  f.rounding_mm = r.number("rounding_mm", f.rounding_mm);
  f.width_mm = r.number("width_mm", f.width_mm);
  f.angle_deg = r.number("angle_deg", f.angle_deg);
  f.size_mm = r.has("pocket_mm") ? r.vec2("pocket_mm", f.size_mm) : r.vec2("size_mm", f.size_mm);
  f.corner_radius_mm = r.number("corner_radius_mm", f.corner_radius_mm);
  f.depth_mm = r.has("pocket_depth_mm") ? r.number("pocket_depth_mm", f.depth_mm) : r.number("depth_mm", f.depth_mm);
  f.wall_mm = r.number("wall_mm", f.wall_mm);
  f.grip_size_mm = r.vec2("grip_mm", f.grip_size_mm);
  f.grip_offset_mm = r.vec2("grip_offset_mm", f.grip_offset_mm);
  f.grip_height_mm = r.number("grip_height_mm", f.grip_height_mm);
  if (f.type == FeatureType::Crease) requirePositive(f.half_width_mm, r.where() + ".half_width_mm");
  return f;
}

Deformation readDeformation(const Reader& r) {
  r.allow({"type", "profile", "position", "diameter_mm", "depth_mm", "ellipticity", "orientation_deg", "rim", "conditions"});
  Deformation d;
  if (r.has("conditions")) {
    const YAML::Node c = r.node()["conditions"];
    if (!c.IsMap()) throw InputError(r.where() + ".conditions", "expected a map of labels");
    for (const auto& kv : c) d.conditions[kv.first.as<std::string>()] = kv.second.as<std::string>();
  }
  try {
    d.type = parseDeformationType(r.text("type", ""));
    d.profile = parseDeformationProfile(r.text("profile", "cosine"));
  } catch (const std::invalid_argument& e) {
    throw InputError(r.where(), e.what());
  }
  if (!r.has("position")) throw InputError(r.where(), "missing position: [x, y] on the panel");
  d.position = r.vec2("position", d.position);
  d.diameter_mm = r.number("diameter_mm", d.diameter_mm);
  d.depth_mm = r.number("depth_mm", d.depth_mm);
  d.ellipticity = r.number("ellipticity", 1.0);
  d.orientation_deg = r.number("orientation_deg", 0.0);
  d.rim = r.number("rim", d.rim);
  requirePositive(d.diameter_mm, r.where() + ".diameter_mm");
  requirePositive(d.depth_mm, r.where() + ".depth_mm");
  if (!(d.ellipticity > 0.0 && d.ellipticity <= 1.0)) throw InputError(r.where() + ".ellipticity", "must be in (0, 1]");
  return d;
}

ScannerParams readScanner(const Reader& r) {
  r.allow({"viewpoint", "look_at", "rays", "spacing_mm", "target_points", "noise_sigma_mm", "noise_incidence_gain",
           "dropout_deg", "holes", "border", "outliers", "density_patches", "ripple"});
  ScannerParams p;
  p.viewpoint = r.vec3("viewpoint", p.viewpoint);
  if (r.has("look_at")) p.look_at = r.vec3("look_at", Eigen::Vector3d::Zero());
  if (r.has("rays")) {
    const auto v = r.numbers("rays", 2);
    p.rays_x = static_cast<int>(v[0]);
    p.rays_y = static_cast<int>(v[1]);
    if (p.rays_x < 2 || p.rays_y < 2) throw InputError(r.where() + ".rays", "needs at least 2 x 2 rays");
  }
  p.spacing_mm = r.number("spacing_mm", p.spacing_mm);
  requirePositive(p.spacing_mm, r.where() + ".spacing_mm");
  const int target = r.integer("target_points", 0);
  if (target < 0) throw InputError(r.where() + ".target_points", "must not be negative");
  p.target_points = static_cast<std::size_t>(target);
  p.noise_sigma_mm = r.number("noise_sigma_mm", 0.0);
  p.noise_incidence_gain = r.number("noise_incidence_gain", 0.0);
  if (p.noise_sigma_mm < 0.0) throw InputError(r.where() + ".noise_sigma_mm", "must not be negative");
  r.range("dropout_deg", p.dropout_start_deg, p.dropout_full_deg);
  if (!(p.dropout_full_deg > p.dropout_start_deg) || p.dropout_full_deg > 90.0)
    throw InputError(r.where() + ".dropout_deg", "expected [start, full] with start < full <= 90");
  if (r.has("holes")) {
    const Reader h = r.child("holes");
    h.allow({"count", "radius_mm", "on_border"});
    p.holes = h.integer("count", 0);
    h.range("radius_mm", p.hole_radius_min_mm, p.hole_radius_max_mm);
    p.holes_on_border = h.boolean("on_border", false);
  }
  if (r.has("border")) {
    const Reader b = r.child("border");
    b.allow({"roughness_mm", "band_mm", "sigma_mm", "dropout", "mixed_pixel_fraction", "mixed_pixel_mm"});
    p.border_roughness_mm = b.number("roughness_mm", 0.0);
    p.border_band_mm = b.number("band_mm", 0.0);
    p.border_sigma_mm = b.number("sigma_mm", 0.0);
    p.border_dropout = b.number("dropout", p.border_dropout);
    p.mixed_pixel_fraction = b.number("mixed_pixel_fraction", 0.0);
    p.mixed_pixel_mm = b.number("mixed_pixel_mm", p.mixed_pixel_mm);
  }
  if (r.has("outliers")) {
    const Reader o = r.child("outliers");
    o.allow({"count", "distance_mm"});
    p.outliers = o.integer("count", 0);
    o.range("distance_mm", p.outlier_min_mm, p.outlier_max_mm);
  }
  if (r.has("density_patches")) {
    const Reader d = r.child("density_patches");
    d.allow({"count", "radius_mm", "keep_fraction", "at"});
    p.density_patches = d.integer("count", 0);
    if (d.has("at")) {
      const YAML::Node list = d.node()["at"];
      if (!list.IsSequence()) throw InputError(d.where() + ".at", "expected a list of {center: [x, y], radius_mm: r}");
      for (std::size_t i = 0; i < list.size(); ++i) {
        const Reader a(list[i], d.where() + ".at[" + std::to_string(i) + "]");
        a.allow({"center", "radius_mm"});
        RangeGrid::Region region{a.vec2("center", Eigen::Vector2d::Zero()), a.number("radius_mm", 0.0)};
        requirePositive(region.radius, a.where() + ".radius_mm");
        p.sparse_patches_at.push_back(region);
      }
    }
    d.range("radius_mm", p.patch_radius_min_mm, p.patch_radius_max_mm);
    p.patch_keep_fraction = d.number("keep_fraction", p.patch_keep_fraction);
  }
  if (r.has("ripple")) readWave(r.child("ripple"), p.ripple_amplitude_mm, p.ripple_wavelength_mm, p.ripple_direction_deg);
  return p;
}

void readPassesAndBackground(const Reader& r, SceneSpec& s) {
  if (r.has("passes")) {
    const Reader p = r.child("passes");
    p.allow({"count", "viewpoint_offset_mm", "misregistration_mm", "misregistration_deg"});
    s.passes.count = p.integer("count", 1);
    if (s.passes.count < 1 || s.passes.count > 2) throw InputError(p.where() + ".count", "expected 1 or 2");
    s.passes.viewpoint_offset_mm = p.vec3("viewpoint_offset_mm", s.passes.viewpoint_offset_mm);
    s.passes.misregistration_mm = p.number("misregistration_mm", 0.0);
    s.passes.misregistration_deg = p.number("misregistration_deg", 0.0);
  }
  if (r.has("background")) {
    const Reader b = r.child("background");
    b.allow({"wall_mm", "wall_margin", "neighbour"});
    s.background.wall_distance_mm = b.number("wall_mm", 0.0);
    s.background.wall_margin = b.number("wall_margin", s.background.wall_margin);
    if (s.background.wall_distance_mm < 0.0) throw InputError(b.where() + ".wall_mm", "must not be negative");
    if (b.has("neighbour")) {
      const Reader n = b.child("neighbour");
      n.allow({"side", "gap_mm", "width_mm", "step_mm"});
      s.background.neighbour = true;
      const std::string side = n.text("side", "+x");
      if (side != "+x" && side != "-x" && side != "+y" && side != "-y") throw InputError(n.where() + ".side", "expected +x, -x, +y or -y");
      s.background.neighbour_side = side;
      s.background.neighbour_gap_mm = n.number("gap_mm", s.background.neighbour_gap_mm);
      s.background.neighbour_width_mm = n.number("width_mm", s.background.neighbour_width_mm);
      s.background.neighbour_step_mm = n.number("step_mm", 0.0);
      requirePositive(s.background.neighbour_gap_mm, n.where() + ".gap_mm");
      requirePositive(s.background.neighbour_width_mm, n.where() + ".width_mm");
    }
  }
  if ((s.passes.count > 1 || s.background.any()) && (s.writesMesh() || s.output.organised))
    throw InputError(r.where(), "two passes or a background are written as points (no mesh, smoothing or organised grid)");
}

// The corpus's bookkeeping: which split the scene is in, its condition labels, and every
// parameter it drew (carried into the truth file).
void readCorpusLabels(const Reader& r, SceneSpec& s) {
  s.split = r.text("split", "");
  if (!s.split.empty() && s.split != "train" && s.split != "test" && s.split != "sealed")
    throw InputError(r.where() + ".split", "expected train, test or sealed");
  if (r.has("conditions")) {
    const YAML::Node c = r.node()["conditions"];
    if (!c.IsMap()) throw InputError(r.where() + ".conditions", "expected a map of labels");
    for (const auto& kv : c) s.conditions[kv.first.as<std::string>()] = kv.second.as<std::string>();
  }
  if (r.has("drawn")) s.drawn_json = yamlToJsonText(r.node()["drawn"]);
}

SceneSpec readScene(const Reader& r) {
  r.allow({"name", "seed", "description", "panel", "features", "deformations", "sampling", "scanner", "exact",
           "smoothing", "output", "operator", "pose", "passes", "background", "split", "conditions", "drawn",
           "real_scan"});
  SceneSpec s;
  s.name = r.text("name", "");
  if (s.name.empty()) throw InputError(r.where(), "missing name");
  if (s.name.find_first_of("/\\ ") != std::string::npos) throw InputError(r.where() + ".name", "must be a plain file name");
  if (r.has("seed")) {
    try {
      s.seed = r.node()["seed"].as<std::uint64_t>();
    } catch (const YAML::Exception&) {
      throw InputError(r.where() + ".seed", "expected a non-negative integer");
    }
  }
  s.description = r.text("description", "");
  if (r.has("panel")) s.shape = readShape(r.child("panel"), s.outline);
  if (r.has("features")) {
    const YAML::Node list = r.node()["features"];
    if (!list.IsSequence()) throw InputError(r.where() + ".features", "expected a list");
    for (std::size_t i = 0; i < list.size(); ++i)
      s.features.push_back(readFeature(Reader(list[i], r.where() + ".features[" + std::to_string(i) + "]")));
  }
  if (r.has("deformations")) {
    const YAML::Node list = r.node()["deformations"];
    if (!list.IsSequence()) throw InputError(r.where() + ".deformations", "expected a list");
    for (std::size_t i = 0; i < list.size(); ++i)
      s.deformations.push_back(readDeformation(Reader(list[i], r.where() + ".deformations[" + std::to_string(i) + "]")));
  }
  const std::string sampling = r.text("sampling", "scanner");
  if (sampling == "scanner") s.sampling = Sampling::Scanner;
  else if (sampling == "exact") s.sampling = Sampling::Exact;
  else throw InputError(r.where() + ".sampling", "expected scanner or exact");
  if (r.has("scanner")) s.scanner = readScanner(r.child("scanner"));
  if (r.has("exact")) {
    const Reader e = r.child("exact");
    e.allow({"spacing_mm", "viewpoint"});
    s.exact_spacing_mm = e.number("spacing_mm", s.exact_spacing_mm);
    requirePositive(s.exact_spacing_mm, e.where() + ".spacing_mm");
    s.exact_viewpoint = e.vec3("viewpoint", s.exact_viewpoint);
  }
  if (r.has("smoothing")) {
    const Reader m = r.child("smoothing");
    m.allow({"iterations", "lambda", "mu"});
    s.smoothing.iterations = m.integer("iterations", 0);
    s.smoothing.lambda = m.number("lambda", s.smoothing.lambda);
    s.smoothing.mu = m.number("mu", 0.0);
  }
  if (r.has("output")) {
    const Reader o = r.child("output");
    o.allow({"format", "mesh", "normals", "units", "shuffle", "organised"});
    s.output.format = o.text("format", "ply");
    s.output.mesh = o.boolean("mesh", false);
    s.output.normals = o.boolean("normals", false);
    s.output.units = o.text("units", "mm");
    if (s.output.units != "mm" && s.output.units != "m") throw InputError(o.where() + ".units", "expected mm or m");
    s.output.shuffle = o.boolean("shuffle", false);
    s.output.organised = o.boolean("organised", false);
    if (s.output.organised && s.output.format != "pcd") throw InputError(o.where() + ".organised", "an organised grid needs format: pcd");
    const std::set<std::string> formats{"ply", "pcd", "xyz", "obj", "stl"};
    if (!formats.count(s.output.format)) throw InputError(o.where() + ".format", "expected ply, pcd, xyz, obj or stl");
    if (s.writesMesh() && (s.output.format == "pcd" || s.output.format == "xyz"))
      throw InputError(o.where() + ".format", "a mesh (mesh: true or smoothing) needs ply, obj or stl");
  }
  if (r.has("operator")) {
    const Reader o = r.child("operator");
    o.allow({"min_size_mm", "max_size_mm"});
    s.min_size_mm = o.number("min_size_mm", s.min_size_mm);
    s.max_size_mm = o.number("max_size_mm", s.max_size_mm);
  }
  if (!(s.min_size_mm > 0.0 && s.max_size_mm >= s.min_size_mm))
    throw InputError(r.where() + ".operator", "needs 0 < min_size_mm <= max_size_mm");
  readPassesAndBackground(r, s);
  readCorpusLabels(r, s);
  if (r.has("real_scan")) {
    const Reader q = r.child("real_scan");
    q.allow({"file", "count", "organised", "units"});
    RealScanSpec real;
    real.file = q.text("file", "");
    if (real.file.empty()) throw InputError(q.where() + ".file", "missing the scan file");
    real.count = q.integer("count", real.count);
    if (real.count < 1) throw InputError(q.where() + ".count", "must be at least 1");
    real.organised = q.boolean("organised", real.organised);
    real.units = q.text("units", real.units);
    if (real.units != "mm" && real.units != "m") throw InputError(q.where() + ".units", "expected mm or m");
    s.real_scan = real;
  }
  if (r.has("pose")) {
    const Reader p = r.child("pose");
    p.allow({"rotate_deg", "translate_mm"});
    s.rotate_deg = p.vec3("rotate_deg", s.rotate_deg);
    s.translate_mm = p.vec3("translate_mm", s.translate_mm);
  }
  return s;
}

// Maps merged recursively (overlay wins), anything else replaced.
YAML::Node merge(const YAML::Node& base, const YAML::Node& overlay) {
  if (!base || base.IsNull()) return YAML::Clone(overlay);
  if (!overlay || overlay.IsNull()) return YAML::Clone(base);
  if (!base.IsMap() || !overlay.IsMap()) return YAML::Clone(overlay);
  YAML::Node out = YAML::Clone(base);
  for (const auto& kv : overlay) {
    const std::string key = kv.first.as<std::string>();
    out[key] = merge(base[key], kv.second);
  }
  return out;
}

// YAML merge keys ("<<: *anchor" or "<<: [*a, *b]"), which yaml-cpp leaves as plain keys:
// the merged maps go under the map's own keys.
YAML::Node resolveMergeKeys(const YAML::Node& node) {
  if (node.IsSequence()) {
    YAML::Node out(YAML::NodeType::Sequence);
    for (const auto& item : node) out.push_back(resolveMergeKeys(item));
    return out;
  }
  if (!node.IsMap()) return YAML::Clone(node);
  YAML::Node own(YAML::NodeType::Map), merged(YAML::NodeType::Map);
  for (const auto& kv : node) {
    const std::string key = kv.first.as<std::string>();
    if (key == "<<") {
      if (kv.second.IsSequence())
        for (const auto& m : kv.second) merged = merge(merged, resolveMergeKeys(m));
      else
        merged = merge(merged, resolveMergeKeys(kv.second));
    } else {
      own[key] = resolveMergeKeys(kv.second);
    }
  }
  return merged.size() ? merge(merged, own) : own;
}

void setDotted(YAML::Node node, const std::string& dotted, const YAML::Node& value, const std::string& where) {
  const auto dot = dotted.find('.');
  const std::string head = dotted.substr(0, dot);
  if (head.empty()) throw InputError(where, "empty key in '" + dotted + "'");
  if (dot == std::string::npos) {
    node[head] = YAML::Clone(value);
    return;
  }
  if (!node[head] || !node[head].IsMap()) node[head] = YAML::Node(YAML::NodeType::Map);
  YAML::Node child = node[head];
  setDotted(child, dotted.substr(dot + 1), value, where);
}

std::string valueLabel(const YAML::Node& value) {
  std::string s = value.Scalar();
  for (char& c : s) {
    if (c == '.') c = 'p';
    else if (c == '-') c = 'm';
    else if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  }
  return s;
}

// One node per combination of the scan's `vary` entries.
std::vector<YAML::Node> expandVariations(const YAML::Node& scan, const std::string& where) {
  if (!scan.IsMap() || !scan["vary"]) return {scan};
  const YAML::Node vary = scan["vary"];
  if (!vary.IsSequence()) throw InputError(where + ".vary", "expected a list of {key, label, values}");
  YAML::Node base = YAML::Clone(scan);
  base.remove("vary");
  std::vector<YAML::Node> out{base};
  for (std::size_t v = 0; v < vary.size(); ++v) {
    const std::string w = where + ".vary[" + std::to_string(v) + "]";
    const YAML::Node entry = vary[v];
    Reader(entry, w).allow({"key", "label", "values", "names"});
    if (!entry["key"] || !entry["values"] || !entry["values"].IsSequence() || entry["values"].size() == 0)
      throw InputError(w, "needs key and a non-empty list of values");
    const std::string key = entry["key"].as<std::string>();
    const std::string label = entry["label"] ? entry["label"].as<std::string>() : std::string();
    const YAML::Node values = entry["values"], names = entry["names"];
    if (names && (!names.IsSequence() || names.size() != values.size()))
      throw InputError(w + ".names", "needs one name per value");
    std::vector<YAML::Node> next;
    for (const YAML::Node& partial : out)
      for (std::size_t i = 0; i < values.size(); ++i) {
        YAML::Node n = YAML::Clone(partial);
        setDotted(n, key, values[i], w);
        const std::string name = n["name"] ? n["name"].as<std::string>() : std::string("scan");
        // Scalars name themselves; lists and maps need `names`, or get their position.
        const std::string suffix = names ? names[i].as<std::string>()
                                         : values[i].IsScalar() ? valueLabel(values[i]) : std::to_string(i + 1);
        n["name"] = name + "_" + label + suffix;
        next.push_back(n);
      }
    out = std::move(next);
  }
  return out;
}

}  // namespace

DesignFeature featureFromYaml(const YAML::Node& node, const std::string& where) { return readFeature(Reader(node, where)); }

std::vector<SceneEntry> parseSceneEntries(const std::string& yaml_text, const std::string& where,
                                          const std::vector<std::string>& splits) {
  YAML::Node root = io::parseYamlTextForKeyPaths(yaml_text, where);
  if (!root || !root.IsMap()) throw InputError(where, "expected a YAML map (one scan, defaults + scans, or distributions)");
  root = resolveMergeKeys(root);
  std::vector<SceneEntry> entries;
  auto add = [&entries](const YAML::Node& n, const std::string& w) {
    YAML::Emitter out;
    out << n;
    SceneEntry e;
    e.name = n["name"] ? n["name"].as<std::string>() : std::string();
    e.split = n["split"] ? n["split"].as<std::string>() : std::string();
    e.where = w;
    e.yaml = out.c_str();
    entries.push_back(std::move(e));
  };
  if (root["distributions"]) {
    Reader(root, where).allow({"distributions", "description"});
    for (const CorpusScene& c : drawCorpus(root["distributions"], where, splits)) add(c.node, where + ": scene " + c.name);
    return entries;
  }
  if (root["scans"]) {
    Reader(root, where).allow({"defaults", "scans", "description"});
    const YAML::Node list = root["scans"];
    if (!list.IsSequence() || list.size() == 0) throw InputError(where + ": scans", "expected a non-empty list");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string w = where + ": scans[" + std::to_string(i) + "]";
      for (const YAML::Node& n : expandVariations(merge(root["defaults"], list[i]), w)) add(n, w);
    }
  } else {
    for (const YAML::Node& n : expandVariations(root, where)) add(n, where);
  }
  std::set<std::string> names;
  for (const SceneEntry& e : entries)
    if (!e.name.empty() && !names.insert(e.name).second) throw InputError(e.where, "duplicate scan name '" + e.name + "'");
  if (!splits.empty())
    entries.erase(std::remove_if(entries.begin(), entries.end(),
                                 [&splits](const SceneEntry& e) { return std::find(splits.begin(), splits.end(), e.split) == splits.end(); }),
                  entries.end());
  return entries;
}

SceneSpec realiseScene(const SceneEntry& entry) {
  return readScene(Reader(io::parseYamlTextForKeyPaths(entry.yaml, entry.where), entry.where));
}

std::vector<SceneSpec> parseSceneSpecs(const std::string& yaml_text, const std::string& where) {
  std::vector<SceneSpec> specs;
  for (const SceneEntry& e : parseSceneEntries(yaml_text, where)) specs.push_back(realiseScene(e));
  return specs;
}

std::string readSpecFile(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path, "scan spec file does not exist");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot open the scan spec file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

std::vector<SceneEntry> loadSceneEntries(const std::string& path, const std::vector<std::string>& splits) {
  return parseSceneEntries(readSpecFile(path), path, splits);
}

std::vector<SceneSpec> loadSceneSpecs(const std::string& path) {
  std::vector<SceneSpec> specs;
  for (const SceneEntry& e : loadSceneEntries(path)) specs.push_back(realiseScene(e));
  return specs;
}

}  // namespace dingdent::synth
