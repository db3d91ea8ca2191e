#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "dingdent/io/scan_writer.h"
#include "stage_support.h"

namespace dingdent::pipeline::stages {
namespace {
struct WritePcd {
  std::string filename;
  explicit WritePcd(const Parameters& p) : filename(p.getString("filename")) {}
  void run(RunContext& context) {
    const std::string name = checkedOutputName(filename, "writers.pcd");
    io::writeCloud((context.output_dir / name).string(), requireCloud(context), context.data.has_normals);
    context.written_files.push_back(name);
    context.stageReport()["file"] = name;
  }
};
}  // namespace

void registerWritersPcd(StageRegistry& registry) {
  registry.add(makeStageInfo<WritePcd>(
      "writers.pcd", "Writes the current cloud (with normals when it has them) as binary PCD into the output folder.",
      {ParamSpec::text("filename", "processed.pcd", "file name inside the output folder")}, bits(DataKind::Points), 0, false));
}

}  // namespace dingdent::pipeline::stages
