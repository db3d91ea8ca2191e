#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "dingdent/filters/cloud_filters.h"
#include "stage_support.h"

namespace dingdent::pipeline::stages {
namespace {
struct CropBox {
  Eigen::Vector3f min, max;
  bool negative;
  explicit CropBox(const Parameters& p)
      : min(p.getVector3("min").cast<float>()), max(p.getVector3("max").cast<float>()), negative(p.getBool("negative")) {}
  void run(RunContext& context) {
    setCloud(context, filters::cropBox(requireCloud(context), min, max, negative), context.data.has_normals);
  }
};
}  // namespace

void registerFiltersCropBox(StageRegistry& registry) {
  registry.add(makeStageInfo<CropBox>(
      "filters.crop_box", "Keeps the points inside an axis-aligned box in mm (pcl::CropBox); negative keeps those outside.",
      {ParamSpec::vector3("min", {-1e9, -1e9, -1e9}, "lower corner x,y,z (mm)"),
       ParamSpec::vector3("max", {1e9, 1e9, 1e9}, "upper corner x,y,z (mm)"),
       ParamSpec::boolean("negative", false, "keep the points outside the box instead")},
      bits(DataKind::Points), bits(DataKind::Points), true));
}

}  // namespace dingdent::pipeline::stages
