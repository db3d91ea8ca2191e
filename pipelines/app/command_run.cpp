#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>

#include "commands.h"
#include "option_values.h"
#include "dingdent/common/error.h"
#include "dingdent/common/log.h"
#include "dingdent/common/progress.h"
#include "dingdent/pipeline/memory_estimate.h"
#include "dingdent/pipeline/scan_run.h"
#include "dingdent/viz/run_report.h"  // report.html after the run (modules/viz)

namespace dingdent::app {
namespace {

struct RunArgs {
  std::string input, config, output, viewpoint, panel, units = "mm";
  double min_size = 5.0, max_size = 50.0;
  std::vector<std::string> overrides;
  std::string max_memory;  // empty: 75% of the physical memory
  std::string progress;    // "json", or empty: on a terminal only
  // What `dingdent batch --progress json` passes each scan's process (hidden options): the
  // descriptor of the batch's stderr, the scan's "INDEX:NAME", the seconds between lines.
  int progress_fd = -1;
  std::string progress_scan;
  double progress_interval = 0.5;
};


void printTable(const nlohmann::json& report, const std::string& output_dir) {
  const auto& found = report["deformations"];
  std::printf("%zu deformation%s found in %s", found.size(), found.size() == 1 ? "" : "s",
              report["input"].get<std::string>().c_str());
  if (!report["rejected"].empty()) std::printf(" (%zu segments rejected)", report["rejected"].size());
  std::printf("\n");
  if (!found.empty()) {
    std::printf("%4s  %-4s  %9s  %28s  %9s  %9s  %10s\n", "id", "type", "certainty", "centroid (mm)", "width mm",
                "depth mm", "area mm2");
    for (const auto& d : found) {
      char centroid[64];
      std::snprintf(centroid, sizeof centroid, "%.1f, %.1f, %.1f", d["centroid"][0].get<double>(),
                    d["centroid"][1].get<double>(), d["centroid"][2].get<double>());
      std::printf("%4d  %-4s  %9.3f  %28s  %9.2f  %9.2f  %10.1f\n", d["id"].get<int>(),
                  d["type"].get<std::string>().c_str(), d["certainty"].get<double>(), centroid,
                  d["width_mm"].get<double>(), d["depth_mm"].get<double>(), d["area_mm2"].get<double>());
    }
  }
  std::printf("report: %s/report.json\n", output_dir.c_str());
}

}  // namespace

void addRunCommand(CLI::App& app, Action& action) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* run = app.add_subcommand("run", "run a chain on a scan and write DIR/report.json");
  run->add_option("input", args->input, "scan: .pcd .ply .obj .stl .xyz .txt (mm unless --units m)")->required();
  run->add_option("--config", args->config, "chain YAML (default: the built-in default chain)");
  run->add_option("--output", args->output, "output folder (default: out/<input stem>)");
  run->add_option("--viewpoint", args->viewpoint, "where the scanner stood, X,Y,Z in mm: the panel's outside faces it");
  run->add_option("--panel", args->panel,
                  "a point X,Y,Z in mm on the panel to analyse (default: the largest surface facing the scanner)");
  run->add_option("--min-size", args->min_size, "smallest deformation diameter of interest, mm")->capture_default_str();
  run->add_option("--max-size", args->max_size, "largest deformation diameter of interest, mm")->capture_default_str();
  run->add_option("--set", args->overrides, "override a parameter: stage.key=value (stage: tag or type); repeatable");
  run->add_option("--units", args->units, "units of the input coordinates")->check(CLI::IsMember({"mm", "m"}))->capture_default_str();
  run->add_option("--progress", args->progress,
                  "json: one JSON line per progress update on stderr (stage, fraction, seconds), for a supervisor")
      ->check(CLI::IsMember({"json"}));
  run->add_option("--progress-fd", args->progress_fd, "--progress json: write the lines to this descriptor")
      ->check(CLI::NonNegativeNumber)->group("");
  run->add_option("--progress-scan", args->progress_scan, "--progress json: INDEX:NAME of the batch's scan")->group("");
  run->add_option("--progress-interval", args->progress_interval, "--progress json: seconds between lines in a stage")
      ->check(CLI::NonNegativeNumber)->group("");
  run->add_option("--max-memory", args->max_memory,
                  "refuse up front a scan estimated to need more (e.g. 16G; 0: no limit; default: 75% of RAM)");
  // The inspection page (modules/viz): first --no-html, second --html-images.
  auto page = std::make_shared<std::pair<bool, bool>>(false, false);
  auto view = std::make_shared<bool>(false);
  run->add_flag("--view", *view, "afterwards, inspect the run in a window (as dingdent view DIR)");
  run->add_flag("--no-html", page->first, "do not write DIR/report.html (the inspection page)");
  run->add_flag("--html-images", page->second,
                "no display: start a virtual one (Xvfb, if installed) for report.html's images");
  run->callback([args, page, view, run, &action] {
    action = [args, page, view, run] {
      if (args->progress == "json") {
        progress::setOutput(progress::Output::Json);
        progress::setJsonInterval(args->progress_interval);
        if (args->progress_fd >= 0) progress::setJsonDescriptor(args->progress_fd);
        const auto colon = args->progress_scan.find(':');
        if (colon != std::string::npos)
          progress::setJsonScan(std::stoll(args->progress_scan.substr(0, colon)), args->progress_scan.substr(colon + 1));
      }
      pipeline::ScanRunOptions options;
      options.input = args->input;
      if (!args->config.empty()) options.config_path = args->config;
      if (!args->output.empty()) options.output_dir = args->output;
      if (!args->viewpoint.empty()) options.viewpoint = parseXyzOption(args->viewpoint, "--viewpoint");
      if (!args->panel.empty()) options.panel_seed = parseXyzOption(args->panel, "--panel");
      options.min_size_mm = args->min_size;
      options.max_size_mm = args->max_size;
      options.unit_scale = args->units == "m" ? 1000.0 : 1.0;
      options.units_given = run->count("--units") > 0;
      options.units_name = args->units;
      options.overrides = args->overrides;
      options.max_memory_bytes = args->max_memory.empty() ? pipeline::defaultMaxMemoryBytes()
                                                          : pipeline::parseMemorySize(args->max_memory);
      const auto result = pipeline::runScan(options);
      printTable(result.report, result.output_dir.string());
      if (!page->first) viz::writeRunReportAfterRun(result.output_dir, page->second);
      if (*view) return viewRunFolder(result.output_dir.string());
      return 0;
    };
  });
}

}  // namespace dingdent::app
