#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "dingdent/filters/cloud_filters.h"
#include "stage_support.h"
#include "dingdent/common/error.h"

namespace dingdent::pipeline::stages {
namespace {
struct PassThrough {
  std::string field;
  float min, max;
  bool negative;
  explicit PassThrough(const Parameters& p)
      : field(p.getString("field")), min(static_cast<float>(p.getDouble("min"))),
        max(static_cast<float>(p.getDouble("max"))), negative(p.getBool("negative")) {}
  void run(RunContext& context) {
    if (min > max) throw InputError("filters.passthrough", "min is larger than max");
    setCloud(context, filters::passThrough(requireCloud(context), field, min, max, negative), context.data.has_normals);
  }
};
}  // namespace

void registerFiltersPassthrough(StageRegistry& registry) {
  registry.add(makeStageInfo<PassThrough>(
      "filters.passthrough", "Keeps the points whose x, y or z lies in [min, max] mm (pcl::PassThrough).",
      {ParamSpec::choice("field", "z", {"x", "y", "z"}, "coordinate to test"),
       ParamSpec::real("min", -1e9, "lowest value kept (mm)"), ParamSpec::real("max", 1e9, "highest value kept (mm)"),
       ParamSpec::boolean("negative", false, "keep the points outside the range instead")},
      bits(DataKind::Points), bits(DataKind::Points), true));
}

}  // namespace dingdent::pipeline::stages
