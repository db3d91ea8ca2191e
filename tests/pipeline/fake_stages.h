#pragma once
// A registry of stand-in stages with declared needs and produces, so chain checking and
// running are tested independently of the real stages.
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <memory>
#include <string>
#include <vector>

#include "dingdent/pipeline/stage_registry.h"

namespace dingdent::test {

// Every run appends "<type>:<points in>" here.
inline std::vector<std::string>& fakeRunLog() {
  static std::vector<std::string> log;
  return log;
}

class FakeStage : public pipeline::Stage {
public:
  FakeStage(std::string type, pipeline::DataSet produces, long long drop)
      : type_(std::move(type)), produces_(produces), drop_(drop) {}
  void run(pipeline::RunContext& context) override {
    const std::size_t n = context.data.cloud ? context.data.cloud->size() : 0;
    fakeRunLog().push_back(type_ + ":" + std::to_string(n));
    if (drop_ > 0 && context.data.cloud) {
      auto smaller = std::make_shared<Cloud>(*context.data.cloud);
      smaller->resize(smaller->size() > static_cast<std::size_t>(drop_) ? smaller->size() - drop_ : 0);
      context.data.cloud = smaller;
    }
    if (produces_ & pipeline::bits(pipeline::DataKind::Normals)) context.data.has_normals = true;
    if (produces_ & pipeline::bits(pipeline::DataKind::Mesh)) context.data.mesh = std::make_shared<geometry::TriangleMesh>();
    context.stageReport()["ran"] = type_;
  }

private:
  std::string type_;
  pipeline::DataSet produces_;
  long long drop_;
};

inline pipeline::StageRegistry fakeRegistry() {
  using namespace pipeline;
  StageRegistry r;
  auto add = [&r](std::string type, DataSet needs, DataSet produces, bool skip_mesh) {
    StageInfo info;
    info.type = type;
    info.summary = "fake " + type;
    info.needs = needs;
    info.produces = produces;
    info.skip_for_mesh_input = skip_mesh;
    info.params = {ParamSpec::integer("drop", 0, "points to drop", 0, 1000),
                   ParamSpec::realAuto("radius", "a radius", 0.0, 100.0),
                   ParamSpec::choice("mode", "a", {"a", "b"}, "a choice"),
                   ParamSpec::boolean("flag", false, "a flag"),
                   ParamSpec::vector3("point", {0, 0, 0}, "a point"),
                   ParamSpec::realList("list", {1.0}, "some numbers", 0.0, 10.0)};
    info.create = [type, produces](const Parameters& p) -> std::unique_ptr<Stage> {
      return std::make_unique<FakeStage>(type, produces, p.getInt("drop"));
    };
    r.add(std::move(info));
  };
  add("filters.fake", bits(DataKind::Points), bits(DataKind::Points), true);
  add("filters.fake_normals", bits(DataKind::Points), DataKind::Points | DataKind::Normals, true);
  add("surface.fake_mesher", DataKind::Points | DataKind::Normals, bits(DataKind::Mesh), true);
  add("analysis.fake", bits(DataKind::Mesh), bits(DataKind::Analysis), false);
  return r;
}

}  // namespace dingdent::test
