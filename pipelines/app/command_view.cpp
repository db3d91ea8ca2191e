// dingdent view RUN_DIR: the inspection scene in an interactive window (keys: see
// dingdent/viz/inspection_viewer.h, also shown in the window).
#include <memory>

#include "commands.h"
#include "dingdent/viz/inspection_viewer.h"
#include "dingdent/viz/run_folder.h"

namespace dingdent::app {

int viewRunFolder(const std::string& run_dir, std::size_t display_triangles) {
  auto run = std::make_shared<viz::RunFolder>(viz::loadRunFolder(run_dir));
  viz::InspectionViewer viewer;
  viewer.setInputRun(run);
  viewer.setDisplayTriangleLimit(display_triangles);
  viewer.spin();
  return 0;
}

void addViewCommand(CLI::App& app, Action& action) {
  auto run_dir = std::make_shared<std::string>();
  auto display_triangles = std::make_shared<std::size_t>(3000000);
  CLI::App* cmd = app.add_subcommand(
      "view", "inspect a run folder in a window: the surface coloured by s, feature voxels, deformations, rejected segments");
  cmd->add_option("run_dir", *run_dir, "run folder written by `dingdent run` (report.json, mesh.ply)")->required();
  cmd->add_option("--display-triangles", *display_triangles,
                  "draw meshes with more triangles than this through a level of detail (for the screen only)")
      ->check(CLI::Range(std::size_t{1000}, std::size_t{1000000000}))
      ->capture_default_str();
  cmd->callback([run_dir, display_triangles, &action] {
    action = [run_dir, display_triangles] { return viewRunFolder(*run_dir, *display_triangles); };
  });
}

}  // namespace dingdent::app
