#pragma once
// A stage is one step of a chain. The registry makes it from its checked Parameters; run()
// reads the context and puts its results back. Throw dingdent::InputError for problems
// with the data ("no points left after cropping"), std::exception for bugs.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "dingdent/pipeline/data_kind.h"
#include "dingdent/pipeline/parameters.h"
#include "dingdent/pipeline/run_context.h"

namespace dingdent::pipeline {

class Stage {
public:
  virtual ~Stage() = default;
  virtual void run(RunContext& context) = 0;
};

struct StageInfo {
  std::string type;        // family.name, e.g. "filters.voxel_grid"
  std::string summary;     // one line for `dingdent stages` and docs/stages.md
  std::vector<ParamSpec> params;
  DataSet needs = 0;
  DataSet produces = 0;
  // Stages that turn points into a surface (filters, normals, meshers) are skipped when
  // the input already is a mesh.
  bool skip_for_mesh_input = false;
  std::function<std::unique_ptr<Stage>(const Parameters&)> create;

  const ParamSpec* findParam(const std::string& name) const;
};

}  // namespace dingdent::pipeline
