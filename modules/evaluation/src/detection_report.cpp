#include "dingdent/evaluation/detection_report.h"

#include "dingdent/common/error.h"
#include "json_file.h"

namespace dingdent::evaluation {

using nlohmann::json;

DetectionReport readDetectionReport(const std::string& path) {
  const json doc = detail::readJsonFile(path, "report");
  if (!doc.is_object()) throw InputError(path, "report is not a JSON object");
  DetectionReport report;
  if (doc.contains("schema")) {
    if (!doc.at("schema").is_string()) throw InputError(path, "\"schema\" is not a string");
    report.schema = doc.at("schema").get<std::string>();
    if (report.schema.rfind("dingdent.report/", 0) != 0)
      throw InputError(path, "schema '" + report.schema + "' is not a dingdent report (dingdent.report/1)");
  }
  if (doc.contains("input") && doc.at("input").is_string()) report.input = doc.at("input").get<std::string>();
  if (doc.contains("units") && doc.at("units").is_string() && doc.at("units").get<std::string>() != "mm")
    throw InputError(path, "report units are '" + doc.at("units").get<std::string>() + "', expected mm");
  if (!doc.contains("deformations") || !doc.at("deformations").is_array())
    throw InputError(path, "report has no \"deformations\" array");
  const json& list = doc.at("deformations");
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string where = path + ": deformations[" + std::to_string(i) + "]";
    const json& d = list[i];
    if (!d.is_object()) throw InputError(where, "is not an object");
    Detection det;
    det.id = d.contains("id") && d.at("id").is_number_integer() ? d.at("id").get<long long>() : static_cast<long long>(i + 1);
    if (!d.contains("type") || !d.at("type").is_string()) throw InputError(where, "missing \"type\"");
    det.type = d.at("type").get<std::string>();
    if (!d.contains("centroid")) throw InputError(where, "missing \"centroid\"");
    det.centroid = detail::readVector3(d.at("centroid"), where + ".centroid");
    if (d.contains("certainty") && d.at("certainty").is_number()) det.certainty = d.at("certainty").get<double>();
    if (d.contains("depth_mm") && d.at("depth_mm").is_number()) det.depth_mm = d.at("depth_mm").get<double>();
    if (d.contains("width_mm") && d.at("width_mm").is_number()) det.width_mm = d.at("width_mm").get<double>();
    if (d.contains("height_mm") && d.at("height_mm").is_number()) det.height_mm = d.at("height_mm").get<double>();
    report.detections.push_back(det);
  }
  return report;
}

}  // namespace dingdent::evaluation
