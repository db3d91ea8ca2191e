#pragma once
// report.json, schema "dingdent.report/1" (an outside contract: fields are only ever added).
#include <nlohmann/json.hpp>

#include <string>

#include "dingdent/report/deformation.h"

namespace dingdent::report {

inline constexpr const char* kReportSchema = "dingdent.report/1";

nlohmann::json toJson(const Deformation& d, bool with_reason);

struct ReportContents {
  std::string input;
  DeformationList deformations;
  DeformationList rejected;
  nlohmann::json stages = nlohmann::json::array();
  nlohmann::json extra = nlohmann::json::object();  // merged at the top level (viewpoint, operator, ...)
};

nlohmann::json makeReport(const ReportContents& contents);

// Writes pretty-printed JSON; throws dingdent::InputError naming the path on failure.
void writeJsonFile(const std::string& path, const nlohmann::json& json);

}  // namespace dingdent::report
