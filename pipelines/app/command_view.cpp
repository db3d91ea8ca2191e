// dingdent view RUN_DIR: the inspection scene in an interactive window (keys: see
// dingdent/viz/inspection_viewer.h, also shown in the window).
#include <memory>

#include "commands.h"
#include "dingdent/viz/inspection_viewer.h"
#include "dingdent/viz/run_folder.h"

namespace dingdent::app {

int viewRunFolder(const std::string& run_dir) {
  auto run = std::make_shared<viz::RunFolder>(viz::loadRunFolder(run_dir));
  viz::InspectionViewer viewer;
  viewer.setInputRun(run);
  viewer.spin();
  return 0;
}

void addViewCommand(CLI::App& app, Action& action) {
  auto run_dir = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand(
      "view", "inspect a run folder in a window: the surface coloured by s, feature voxels, deformations, rejected segments");
  cmd->add_option("run_dir", *run_dir, "run folder written by `dingdent run` (report.json, mesh.ply)")->required();
  cmd->callback([run_dir, &action] {
    action = [run_dir] { return viewRunFolder(*run_dir); };
  });
}

}  // namespace dingdent::app
