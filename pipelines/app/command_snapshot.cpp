// dingdent snapshot RUN_DIR --output PNG [--deformation ID] [--size WxH] [--colour C]
// [--deviation-range MM]: the inspection
// scene rendered off screen. Headless machines: xvfb-run -a dingdent snapshot ...
#include <iostream>
#include <memory>

#include "commands.h"
#include "dingdent/common/error.h"
#include "dingdent/viz/run_folder.h"
#include "dingdent/viz/run_report.h"
#include "dingdent/viz/snapshot.h"

namespace dingdent::app {
namespace {
struct SnapshotArgs {
  std::string run_dir, output, size = "1600x1000", colour = "s";
  int deformation = 0;
  double deviation_range = 0.0;
  bool html = false;
};
}  // namespace

void addSnapshotCommand(CLI::App& app, Action& action) {
  auto args = std::make_shared<SnapshotArgs>();
  CLI::App* cmd = app.add_subcommand(
      "snapshot", "render a run folder's inspection scene to PNG off screen (no display: run it under xvfb-run -a)");
  cmd->add_option("run_dir", args->run_dir, "run folder written by `dingdent run` (report.json, mesh.ply)")->required();
  cmd->add_option("--output,-o", args->output, "PNG file to write");
  cmd->add_option("--deformation", args->deformation, "close up on this deformation id (report.json); default: whole panel");
  cmd->add_option("--size", args->size, "image size WIDTHxHEIGHT in pixels")->capture_default_str();
  cmd->add_option("--colour", args->colour,
                  "colour the surface by s, deviation (mm above/below the local reference, zero white) or segments")
      ->check(CLI::IsMember({"s", "deviation", "segments"}))
      ->capture_default_str();
  cmd->add_option("--deviation-range", args->deviation_range,
                  "the deviation map's +- range in mm (default: the deepest deformation found)")
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--html", args->html, "instead: (re)write RUN_DIR/report.html with all its images");
  cmd->callback([args, &action] {
    action = [args] {
      if (args->html) {
        viz::RunReportOptions options;
        options.images = viz::RunReportOptions::Images::Require;
        const auto result = viz::writeRunReport(args->run_dir, options);
        std::cout << "report: " << result.path.string() << "\n";
        return 0;
      }
      if (args->output.empty()) throw InputError("--output", "is required: the PNG file to write");
      const auto [w, h] = viz::parseImageSize(args->size, "--size");
      auto run = std::make_shared<viz::RunFolder>(viz::loadRunFolder(args->run_dir));
      viz::SnapshotRenderer renderer;
      renderer.setInputRun(run);
      renderer.setSize(w, h);
      renderer.setDeformation(args->deformation);
      renderer.setColouring(viz::parseColouring(args->colour));
      renderer.setDeviationRange(args->deviation_range);
      renderer.render(args->output);
      std::cout << "snapshot: " << args->output << " (" << w << "x" << h << ")\n";
      return 0;
    };
  });
}

}  // namespace dingdent::app
