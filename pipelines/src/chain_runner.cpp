#include "dingdent/pipeline/chain_runner.h"

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <chrono>
#include <map>
#include <sstream>

#include "dingdent/common/error.h"
#include "dingdent/common/log.h"
#include "dingdent/common/progress.h"

namespace dingdent::pipeline {

std::string describeData(const ChainData& data) {
  std::ostringstream os;
  const std::size_t points = data.cloud ? data.cloud->size() : 0;
  os << points << " points";
  if (data.has_normals && points) os << " with normals";
  if (data.mesh) os << ", " << data.mesh->triangles.size() << " triangles";
  return os.str();
}

namespace {
std::string formatMs(double ms) {
  std::ostringstream os;
  os.setf(std::ios::fixed);
  os.precision(ms < 10 ? 1 : 0);
  os << ms << " ms";
  return os.str();
}
}  // namespace

std::vector<StageRecord> runChain(const Chain& chain, RunContext& context, bool input_is_mesh) {
  std::vector<StageRecord> records;
  std::map<std::string, ChainData> after_tag;
  for (std::size_t i = 0; i < chain.stages.size(); ++i) {
    const StageConfig& config = chain.stages[i];
    StageRecord record;
    record.name = config.name();
    record.type = config.type;
    if (!config.inputs.empty()) context.data = after_tag.at(config.inputs.front());
    record.in = describeData(context.data);
    const std::string prefix = "[" + std::to_string(i + 1) + "/" + std::to_string(chain.stages.size()) + "] " + record.name;

    if (input_is_mesh && config.info->skip_for_mesh_input) {
      record.skipped = true;
      record.skip_reason = "input is already a mesh";
      record.out = record.in;
      log::info(prefix + ": skipped (input is already a mesh)");
    } else {
      context.current_stage_report = nlohmann::json::object();
      log::progress(prefix + ": running on " + record.in + " ...");
      const auto start = std::chrono::steady_clock::now();
      // Held only while it has an adjacency that may carry over to the stage's new mesh.
      geometry::TriangleMesh::ConstPtr mesh_before;
      if (context.data.adjacency && context.data.adjacency_of.lock() == context.data.mesh) mesh_before = context.data.mesh;
      progress::beginStage(record.name, i, chain.stages.size());
      try {
        auto stage = config.info->create(config.params);
        stage->run(context);
        progress::endStage();
        context.keepAdjacencyIfSameTriangles(mesh_before);
        mesh_before.reset();
      } catch (const InputError& e) {
        throw InputError(e.where().empty() ? context.input_path : e.where(), "stage " + record.name + ": " + e.problem());
      } catch (const std::exception& e) {
        throw InputError(context.input_path, "stage " + record.name + " failed: " + e.what());
      }
      record.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
      record.out = describeData(context.data);
      record.extra = context.current_stage_report;
      log::info(prefix + ": " + record.in + " -> " + record.out + " (" + formatMs(record.ms) + ")");
    }
    if (!config.tag.empty()) after_tag[config.tag] = context.data;
    records.push_back(std::move(record));
  }
  return records;
}

}  // namespace dingdent::pipeline
