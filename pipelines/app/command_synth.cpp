// dingdent synth SPEC.yaml --output DIR: synthetic scans with ground truth (modules/synth).
#include <cstdio>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "commands.h"
#include "dingdent/common/error.h"
#include "dingdent/common/log.h"
#include "dingdent/synth/scene_generator.h"
#include "dingdent/synth/scene_spec_loader.h"

namespace dingdent::app {
namespace {

struct SynthArgs {
  std::vector<std::string> specs;
  std::string output = "out/synth";
  std::vector<std::string> only;
  bool list = false;
};

int runSynth(const SynthArgs& args) {
  std::vector<synth::SceneSpec> all;
  for (const std::string& path : args.specs) {
    auto specs = synth::loadSceneSpecs(path);
    all.insert(all.end(), specs.begin(), specs.end());
  }
  std::set<std::string> wanted(args.only.begin(), args.only.end()), seen;
  std::vector<synth::SceneSpec> chosen;
  for (const auto& s : all) {
    if (!seen.insert(s.name).second) throw InputError(s.name, "scan name used twice across the spec files");
    if (wanted.empty() || wanted.count(s.name)) chosen.push_back(s);
  }
  for (const std::string& name : wanted)
    if (!seen.count(name)) throw InputError("--only", "no scan named '" + name + "' in the spec files");
  if (args.list) {
    for (const auto& s : chosen)
      std::printf("%s  (%s, %zu deformation%s)%s%s\n", s.name.c_str(), s.sampling == synth::Sampling::Exact ? "exact" : "scanner",
                  s.deformations.size(), s.deformations.size() == 1 ? "" : "s", s.description.empty() ? "" : "  ",
                  s.description.c_str());
    return 0;
  }
  log::Progress progress("synth", chosen.size());
  for (std::size_t i = 0; i < chosen.size(); ++i) {
    synth::SceneGenerator generator;
    generator.setSpec(chosen[i]);
    const synth::GeneratedScene scene = generator.generate();
    const auto files = generator.write(scene, args.output);
    std::printf("%s: %zu points%s, %zu deformation%s -> %s/%s\n", scene.name.c_str(), scene.mesh ? scene.mesh->vertexCount() : scene.grid.validCount(),
                scene.mesh ? (", " + std::to_string(scene.mesh->triangleCount()) + " triangles").c_str() : "",
                scene.truth.deformations.size(), scene.truth.deformations.size() == 1 ? "" : "s", args.output.c_str(),
                files.front().c_str());
    progress.update(i + 1);
  }
  progress.finish();
  return 0;
}

}  // namespace

void addSynthCommand(CLI::App& app, Action& action) {
  auto args = std::make_shared<SynthArgs>();
  CLI::App* cmd = app.add_subcommand("synth", "make synthetic scans with ground truth (NAME.<ext> + NAME.truth.json) from YAML specs");
  cmd->add_option("spec", args->specs, "scan spec YAML file(s), see docs/scans.md")->required()->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", args->output, "output folder")->capture_default_str();
  cmd->add_option("--only", args->only, "make only the scans with these names; repeatable");
  cmd->add_flag("--list", args->list, "list the scans the specs describe and exit");
  cmd->callback([args, &action] { action = [args] { return runSynth(*args); }; });
}

}  // namespace dingdent::app
