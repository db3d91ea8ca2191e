// dingdent: finds dings and dents on body panels in 3D scans. See README.md and docs/.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <iostream>
#include <new>

#include "commands.h"
#include "dingdent/common/error.h"
#include "dingdent/common/log.h"
#include "dingdent/pipeline/version.h"

int main(int argc, char** argv) {
  using namespace dingdent;
  CLI::App app{"dingdent " + std::string(pipeline::kVersion) +
               ": finds dings and dents on automotive body panels in 3D scans, without a CAD model."};
  app.require_subcommand(1);
  app.fallthrough();  // --quiet/--verbose work after the subcommand too
  app.set_version_flag("--version", std::string("dingdent ") + pipeline::kVersion);
  bool quiet = false, verbose = false;
  app.add_flag("-q,--quiet", quiet, "only errors on stderr")->group("Output");
  app.add_flag("-v,--verbose", verbose, "more detail on stderr")->group("Output");

  app::Action action;
  app::addRunCommand(app, action);
  app::addValidateCommand(app, action);
  app::addStagesCommand(app, action);
  app::addSynthCommand(app, action);
  app::addEvaluateCommand(app, action);
  app::addEvaluateSuiteCommand(app, action);
  app::addReconstructCommand(app, action);
  app::addBatchCommand(app, action);
  app::addViewCommand(app, action);
  app::addSnapshotCommand(app, action);
  app::addExperimentCommand(app, action);

  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return app.exit(e);  // --help, --version
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "dingdent: error: " << e.what() << " (see dingdent --help)\n";
    return 2;
  }
  log::setLevel(quiet ? log::Level::Quiet : verbose ? log::Level::Verbose : log::Level::Normal);
  try {
    return action ? action() : 0;
  } catch (const InputError& e) {
    std::cerr << "dingdent: error: " << e.what() << "\n";
    return 2;
  } catch (const std::bad_alloc&) {
    std::cerr << "dingdent: error: out of memory\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "dingdent: error: internal error: " << e.what() << "\n";
    return 2;
  }
}
