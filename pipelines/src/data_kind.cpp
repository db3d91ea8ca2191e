#include "dingdent/pipeline/data_kind.h"

namespace dingdent::pipeline {

std::string describeDataSet(DataSet set) {
  static const std::pair<DataKind, const char*> names[] = {
      {DataKind::Points, "points"},     {DataKind::Normals, "normals"},   {DataKind::Mesh, "mesh"},
      {DataKind::Analysis, "analysis"}, {DataKind::Segments, "segments"}, {DataKind::Deformations, "deformations"}};
  std::string text;
  for (const auto& [kind, name] : names)
    if (set & bits(kind)) text += (text.empty() ? "" : ", ") + std::string(name);
  return text.empty() ? "nothing" : text;
}

}  // namespace dingdent::pipeline
