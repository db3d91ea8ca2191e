#include "dingdent/report/report_json.h"

#include <cmath>
#include <fstream>

#include "dingdent/common/error.h"

namespace dingdent::report {
namespace {
nlohmann::json vec(const Eigen::Vector3d& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); }
}  // namespace

nlohmann::json toJson(const Deformation& d, bool with_reason) {
  nlohmann::json j = {{"id", d.id},
                      {"type", toString(d.type)},
                      {"certainty", d.certainty},
                      {"centroid", vec(d.centroid)},
                      {"normal", vec(d.normal)},
                      {"area_mm2", d.area_mm2},
                      {"depth_mm", d.depth_mm},
                      {"width_mm", d.width_mm},
                      {"height_mm", d.height_mm},
                      {"bbox", {{"min", vec(d.bbox_min)}, {"max", vec(d.bbox_max)}}}};
  if (with_reason) j["reason"] = d.reason;
  return j;
}

nlohmann::json makeReport(const ReportContents& contents) {
  nlohmann::json report = {{"schema", kReportSchema}, {"input", contents.input}, {"units", "mm"}};
  report["deformations"] = nlohmann::json::array();
  for (const auto& d : contents.deformations) report["deformations"].push_back(toJson(d, false));
  report["rejected"] = nlohmann::json::array();
  for (const auto& d : contents.rejected) report["rejected"].push_back(toJson(d, true));
  report["stages"] = contents.stages;
  for (const auto& [key, value] : contents.extra.items())
    if (!report.contains(key)) report[key] = value;
  return report;
}

void writeJsonFile(const std::string& path, const nlohmann::json& json) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw InputError(path, "cannot be written");
  // NaN has no JSON form; nlohmann writes null for it, which readers accept.
  out << json.dump(2) << '\n';
  if (!out) throw InputError(path, "write failed (disk full?)");
}

}  // namespace dingdent::report
