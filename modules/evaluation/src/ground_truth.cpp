#include "dingdent/evaluation/ground_truth.h"

#include <cmath>
#include <cstdio>
#include <fstream>

#include "dingdent/common/error.h"
#include "json_file.h"

namespace dingdent::evaluation {

using nlohmann::json;

namespace {

std::map<std::string, std::string> readLabels(const json& parent, const std::string& where) {
  std::map<std::string, std::string> labels;
  if (!parent.contains("conditions") || parent.at("conditions").is_null()) return labels;
  const json& c = parent.at("conditions");
  if (!c.is_object()) throw InputError(where, "\"conditions\" is not an object of labels");
  for (const auto& [key, value] : c.items()) {
    if (!value.is_string()) throw InputError(where + ".conditions." + key, "a condition label must be a string");
    labels[key] = value.get<std::string>();
  }
  return labels;
}

// A figure of the scanner: `key` at the top level, else the corpus's drawn value at
// `drawn_pointer`, else 0 (unknown); a non-negative number.
double readScannerFigure(const json& doc, const char* key, const char* drawn_pointer, const std::string& path,
                         const char* what) {
  double value = 0.0;
  if (doc.contains(key) && !doc.at(key).is_null()) {
    value = detail::readNumber(doc, key, path);
  } else {
    const json::json_pointer drawn(drawn_pointer);
    if (doc.contains(drawn) && doc.at(drawn).is_number()) value = doc.at(drawn).get<double>();
  }
  if (!(value >= 0.0) || !std::isfinite(value)) throw InputError(path, std::string(what) + " must be a non-negative number");
  return value;
}

}  // namespace

GroundTruth readGroundTruth(const std::string& path) {
  const json doc = detail::readJsonFile(path, "truth");
  if (!doc.is_object()) throw InputError(path, "truth file is not a JSON object");
  if (!doc.contains("deformations") || !doc.at("deformations").is_array())
    throw InputError(path, "truth file has no \"deformations\" array");
  GroundTruth truth;
  const json& list = doc.at("deformations");
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string where = path + ": deformations[" + std::to_string(i) + "]";
    const json& d = list[i];
    if (!d.is_object()) throw InputError(where, "is not an object");
    TruthDeformation t;
    if (!d.contains("type") || !d.at("type").is_string()) throw InputError(where, "missing \"type\"");
    t.type = d.at("type").get<std::string>();
    if (t.type != "ding" && t.type != "dent") throw InputError(where, "type '" + t.type + "' is neither ding nor dent");
    if (!d.contains("center")) throw InputError(where, "missing \"center\"");
    t.center = detail::readVector3(d.at("center"), where + ".center");
    t.radius_mm = detail::readNumber(d, "radius_mm", where);
    t.depth_mm = detail::readNumber(d, "depth_mm", where);
    if (!(t.radius_mm > 0.0)) throw InputError(where, "radius_mm must be positive");
    if (d.contains("profile") && d.at("profile").is_string()) t.profile = d.at("profile").get<std::string>();
    if (d.contains("minor_radius_mm") && d.at("minor_radius_mm").is_number()) t.minor_radius_mm = d.at("minor_radius_mm").get<double>();
    if (d.contains("orientation_deg") && d.at("orientation_deg").is_number()) t.orientation_deg = d.at("orientation_deg").get<double>();
    if (d.contains("normal")) t.normal = detail::readVector3(d.at("normal"), where + ".normal");
    t.conditions = readLabels(d, where);
    truth.deformations.push_back(t);
  }
  if (doc.contains("operator")) {
    const json& op = doc.at("operator");
    truth.min_size_mm = detail::readNumber(op, "min_size_mm", path + ": operator");
    truth.max_size_mm = detail::readNumber(op, "max_size_mm", path + ": operator");
    if (!(truth.min_size_mm > 0.0) || !(truth.max_size_mm >= truth.min_size_mm))
      throw InputError(path + ": operator", "needs 0 < min_size_mm <= max_size_mm");
  }
  if (doc.contains("viewpoint") && !doc.at("viewpoint").is_null())
    truth.viewpoint = detail::readVector3(doc.at("viewpoint"), path + ": viewpoint");
  if (doc.contains("scan") && doc.at("scan").is_string()) truth.scan = doc.at("scan").get<std::string>();
  if (doc.contains("noise_sigma_mm") && !doc.at("noise_sigma_mm").is_null()) {
    truth.noise_sigma_mm = detail::readNumber(doc, "noise_sigma_mm", path);
    if (!(truth.noise_sigma_mm >= 0.0) || !std::isfinite(truth.noise_sigma_mm))
      throw InputError(path, "\"noise_sigma_mm\" must be a non-negative number");
  }
  if (doc.contains("split") && doc.at("split").is_string()) truth.split = doc.at("split").get<std::string>();
  if (doc.contains("units") && doc.at("units").is_string()) {
    truth.units = doc.at("units").get<std::string>();
    if (truth.units != "mm" && truth.units != "m") throw InputError(path, "\"units\" must be \"mm\" or \"m\", not '" + truth.units + "'");
  }
  truth.conditions = readLabels(doc, path);
  if (doc.contains("drawn") && !doc.at("drawn").is_null()) truth.drawn_json = doc.at("drawn").dump();
  truth.ripple_amplitude_mm =
      readScannerFigure(doc, "ripple_amplitude_mm", "/drawn/scanner/ripple/amplitude_mm", path, "the ripple amplitude");
  truth.spacing_mm = readScannerFigure(doc, "spacing_mm", "/drawn/scanner/spacing_mm", path, "the point spacing");
  return truth;
}

bool inTargetScope(const TruthDeformation& d, const GroundTruth& truth) {
  constexpr double slack = 1e-9;
  const double diameter = 2.0 * d.radius_mm;
  if (truth.max_size_mm > 0.0 &&
      (diameter < truth.min_size_mm * (1.0 - slack) || diameter > truth.max_size_mm * (1.0 + slack)))
    return false;
  return d.depth_mm >= kTargetDepthToNoise * truth.noise_sigma_mm * (1.0 - slack) &&
         d.depth_mm >= kTargetDepthToRipple * truth.ripple_amplitude_mm * (1.0 - slack);
}

std::string describeTargetScope(const GroundTruth& truth) {
  char buffer[160];
  std::string out;
  if (truth.max_size_mm > 0.0) {
    std::snprintf(buffer, sizeof buffer, "diameter %g-%g mm", truth.min_size_mm, truth.max_size_mm);
    out = buffer;
  } else {
    out = "any diameter (no operator range)";
  }
  if (truth.noise_sigma_mm > 0.0) {
    std::snprintf(buffer, sizeof buffer, ", depth >= %g x noise %g mm", kTargetDepthToNoise, truth.noise_sigma_mm);
    out += buffer;
  } else {
    out += ", any depth (noise unknown or none)";
  }
  if (truth.ripple_amplitude_mm > 0.0) {
    std::snprintf(buffer, sizeof buffer, ", >= %g x ripple %g mm", kTargetDepthToRipple, truth.ripple_amplitude_mm);
    out += buffer;
  }
  return out;
}

void writeGroundTruth(const std::string& path, const GroundTruth& truth) {
  auto vec = [](const Eigen::Vector3d& v) {
    auto r = [](double x) { return std::round(x * 1e4) / 1e4; };
    return json::array({r(v.x()), r(v.y()), r(v.z())});
  };
  json doc;
  doc["deformations"] = json::array();
  for (const TruthDeformation& t : truth.deformations) {
    json d;
    d["type"] = t.type;
    d["center"] = vec(t.center);
    d["radius_mm"] = t.radius_mm;
    d["depth_mm"] = t.depth_mm;
    if (!t.profile.empty()) d["profile"] = t.profile;
    if (t.minor_radius_mm > 0.0) d["minor_radius_mm"] = t.minor_radius_mm;
    d["orientation_deg"] = t.orientation_deg;
    if (t.normal.squaredNorm() > 0.0) d["normal"] = vec(t.normal);
    if (!t.conditions.empty()) d["conditions"] = t.conditions;
    doc["deformations"].push_back(d);
  }
  doc["operator"] = {{"min_size_mm", truth.min_size_mm}, {"max_size_mm", truth.max_size_mm}};
  doc["viewpoint"] = truth.viewpoint ? vec(*truth.viewpoint) : json(nullptr);
  if (!truth.scan.empty()) doc["scan"] = truth.scan;
  doc["noise_sigma_mm"] = truth.noise_sigma_mm;
  if (truth.ripple_amplitude_mm > 0.0) doc["ripple_amplitude_mm"] = truth.ripple_amplitude_mm;
  if (truth.spacing_mm > 0.0) doc["spacing_mm"] = truth.spacing_mm;
  if (!truth.split.empty()) doc["split"] = truth.split;
  if (truth.units != "mm") doc["units"] = truth.units;
  if (!truth.conditions.empty()) doc["conditions"] = truth.conditions;
  if (!truth.drawn_json.empty()) doc["drawn"] = json::parse(truth.drawn_json);
  std::ofstream out(path, std::ios::binary);
  if (!out) throw InputError(path, "cannot write the truth file");
  out << doc.dump(2) << "\n";
  if (!out) throw InputError(path, "cannot write the truth file");
}

}  // namespace dingdent::evaluation
