#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "dingdent/filters/cloud_filters.h"
#include "stage_support.h"

namespace dingdent::pipeline::stages {
namespace {
struct StatisticalOutlier {
  int mean_k;
  double stddev;
  explicit StatisticalOutlier(const Parameters& p) : mean_k(static_cast<int>(p.getInt("mean_k"))), stddev(p.getDouble("stddev")) {}
  void run(RunContext& context) {
    const Cloud& in = requireCloud(context);
    auto out = filters::statisticalOutlierRemoval(in, mean_k, stddev);
    context.stageReport()["removed"] = in.size() - out->size();
    setCloud(context, out, context.data.has_normals);
  }
};
}  // namespace

void registerFiltersStatisticalOutlier(StageRegistry& registry) {
  registry.add(makeStageInfo<StatisticalOutlier>(
      "filters.statistical_outlier",
      "Drops points whose mean distance to their mean_k neighbours exceeds the cloud's mean by stddev "
      "standard deviations (pcl::StatisticalOutlierRemoval).",
      {ParamSpec::integer("mean_k", 16, "neighbours per point", 1, 1000),
       ParamSpec::real("stddev", 3.0, "standard deviations above the mean distance that make an outlier", 0.01, 100)},
      bits(DataKind::Points), bits(DataKind::Points), true));
}

}  // namespace dingdent::pipeline::stages
