#pragma once
// The dingdent command line: one file per subcommand (command_<name>.cpp), each adding its
// CLI11 subcommand and the action to run when it is chosen. main.cpp turns exceptions
// into "dingdent: error: ..." and exit code 2.
#include <CLI/CLI.hpp>

#include <functional>
#include <cstddef>
#include <string>

namespace dingdent::app {

// The action returns the process exit code: 0 success, 1 "ran, but found a problem the
// caller must see" (e.g. batch with failures), 2 bad input or bad config.
using Action = std::function<int()>;

void addRunCommand(CLI::App& app, Action& action);
void addValidateCommand(CLI::App& app, Action& action);
void addStagesCommand(CLI::App& app, Action& action);
void addSynthCommand(CLI::App& app, Action& action);
void addEvaluateCommand(CLI::App& app, Action& action);
void addEvaluateSuiteCommand(CLI::App& app, Action& action);
void addReconstructCommand(CLI::App& app, Action& action);
void addBatchCommand(CLI::App& app, Action& action);
void addViewCommand(CLI::App& app, Action& action);
// The inspection window on a run folder (dingdent view, run --view); exit code.
// display_triangles: meshes above it are drawn through a level of detail (viz/display_level.h).
int viewRunFolder(const std::string& run_dir, std::size_t display_triangles = 3000000);
void addSnapshotCommand(CLI::App& app, Action& action);
void addExperimentCommand(CLI::App& app, Action& action);
void addFitCertaintyCommand(CLI::App& app, Action& action);
void addMergeCommand(CLI::App& app, Action& action);

}  // namespace dingdent::app
