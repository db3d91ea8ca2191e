#include "dingdent/pipeline/run_context.h"

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "dingdent/filters/point_spacing.h"

namespace dingdent::pipeline {

DataSet ChainData::available() const {
  DataSet set = 0;
  if (cloud && !cloud->empty()) {
    set |= bits(DataKind::Points);
    if (has_normals) set |= bits(DataKind::Normals);
  }
  if (mesh && !mesh->triangles.empty()) set |= bits(DataKind::Mesh);
  if (analysis) set |= bits(DataKind::Analysis);
  if (segments) set |= bits(DataKind::Segments);
  if (deformations) set |= bits(DataKind::Deformations);
  return set;
}

double RunContext::pointSpacing() {
  if (!data.cloud) return 0.0;
  if (!spacing_ || spacing_of_.lock() != data.cloud) {
    spacing_ = filters::meanPointSpacing(*data.cloud);
    spacing_of_ = data.cloud;
  }
  return *spacing_;
}

}  // namespace dingdent::pipeline
