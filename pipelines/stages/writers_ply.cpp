#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "dingdent/io/scan_writer.h"
#include "stage_support.h"
#include "dingdent/common/error.h"

namespace dingdent::pipeline::stages {
namespace {
struct WritePly {
  std::string filename, what;
  explicit WritePly(const Parameters& p) : filename(p.getString("filename")), what(p.getString("what")) {}
  void run(RunContext& context) {
    const std::string name = checkedOutputName(filename, "writers.ply");
    const std::string path = (context.output_dir / name).string();
    const bool mesh = what == "mesh" || (what == "auto" && context.data.mesh && !context.data.mesh->triangles.empty());
    if (mesh) {
      if (!context.data.mesh) throw InputError("writers.ply", "what: mesh, but no stage before it made a mesh");
      io::writeMesh(path, *context.data.mesh);
    } else {
      io::writeCloud(path, requireCloud(context), context.data.has_normals);
    }
    context.written_files.push_back(name);
    context.stageReport()["file"] = name;
    context.stageReport()["what"] = mesh ? "mesh" : "cloud";
  }
};
}  // namespace

void registerWritersPly(StageRegistry& registry) {
  registry.add(makeStageInfo<WritePly>(
      "writers.ply", "Writes the current mesh (or cloud) as binary PLY into the output folder.",
      {ParamSpec::text("filename", "processed.ply", "file name inside the output folder"),
       ParamSpec::choice("what", "auto", {"auto", "cloud", "mesh"}, "auto: the mesh when there is one, else the cloud")},
      bits(DataKind::Points), 0, false));
}

}  // namespace dingdent::pipeline::stages
