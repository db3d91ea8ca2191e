// dingdent synth SPEC.yaml --output DIR: synthetic scans with ground truth (modules/synth).
#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <memory>
#include <new>
#include <set>
#include <string>
#include <vector>

#include "commands.h"
#include "dingdent/common/error.h"
#include "dingdent/common/log.h"
#include "dingdent/common/printable.h"
#include "dingdent/common/stop_signals.h"
#include "dingdent/common/temporary_output.h"
#include "dingdent/synth/corpus_redraw.h"
#include "dingdent/synth/scene_generator.h"
#include "dingdent/synth/scene_spec_loader.h"

namespace dingdent::app {
namespace {

struct SynthArgs {
  std::vector<std::string> specs;
  std::string output = "out/synth";
  std::vector<std::string> only;
  std::vector<std::string> splits;
  long long redraw_seed = -1;  // --redraw: a validation draw (corpus_redraw.h)
  int redraw_scenes = 0;
  int jobs = 1;
  bool list = false;
  bool print = false;
};

std::vector<synth::SceneEntry> chosenEntries(const SynthArgs& args) {
  for (const std::string& s : args.splits)
    if (s != "train" && s != "test" && s != "sealed") throw InputError("--split", "'" + s + "' is not train, test or sealed");
  if (args.redraw_seed >= 0 && !args.splits.empty() && (args.splits.size() > 1 || args.splits.front() != "train"))
    throw InputError("--split", "a redraw's scenes are all train: --split test or sealed would make none");
  if (args.redraw_seed < 0 && args.redraw_scenes != 0) throw InputError("--scenes", "only with --redraw");
  if (args.redraw_scenes < 0) throw InputError("--scenes", "must be at least 1 (0 or absent: as many as the corpus has)");
  std::vector<synth::SceneEntry> all;
  for (const std::string& path : args.specs) {
    auto entries = args.redraw_seed >= 0 ? synth::loadRedrawnCorpus(path, {static_cast<std::uint64_t>(args.redraw_seed), args.redraw_scenes})
                                         : synth::loadSceneEntries(path, args.splits);
    all.insert(all.end(), entries.begin(), entries.end());
  }
  std::set<std::string> wanted(args.only.begin(), args.only.end()), seen;
  std::vector<synth::SceneEntry> chosen;
  for (const auto& e : all) {
    if (!seen.insert(e.name).second) throw InputError(e.name, "scan name used twice across the spec files");
    if (wanted.empty() || wanted.count(e.name)) chosen.push_back(e);
  }
  for (const std::string& name : wanted)
    if (!seen.count(name)) throw InputError("--only", "no scan named '" + name + "' in the spec files");
  return chosen;
}

std::size_t pointCount(const synth::GeneratedScene& scene) {
  if (scene.mesh) return scene.mesh->vertexCount();
  if (scene.real) return static_cast<std::size_t>(std::count_if(scene.real->points.begin(), scene.real->points.end(),
                                                                [](const Eigen::Vector3f& p) { return p.allFinite(); }));
  return scene.grid.validCount() + scene.extra_points.size();
}

void makeScene(const synth::SceneEntry& entry, const std::string& output) {
  synth::SceneGenerator generator;
  generator.setSpec(synth::realiseScene(entry));
  const synth::GeneratedScene scene = generator.generate();
  const auto files = generator.write(scene, output);
  std::printf("%s: %zu points%s, %zu deformation%s -> %s/%s\n", scene.name.c_str(), pointCount(scene),
              scene.mesh ? (", " + std::to_string(scene.mesh->triangleCount()) + " triangles").c_str() : "",
              scene.truth.deformations.size(), scene.truth.deformations.size() == 1 ? "" : "s", output.c_str(), files.front().c_str());
  std::fflush(stdout);
}

// `jobs` child processes take the next scene from a counter they share until none is left
// (scenes differ a hundredfold in size, so a fixed share would leave one child with the big
// ones). Scenes are independent and deterministic: the files are the same whatever the number
// of jobs. A child stops at its first error, printed as every dingdent error is; the parent
// then fails too.
int makeScenesInProcesses(const std::vector<synth::SceneEntry>& chosen, const SynthArgs& args) {
  void* shared = mmap(nullptr, sizeof(std::atomic<std::size_t>), PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
  if (shared == MAP_FAILED) throw InputError("--jobs", "cannot share the scene counter between processes");
  auto* next = new (shared) std::atomic<std::size_t>(0);
  std::vector<pid_t> children;
  for (int j = 0; j < args.jobs; ++j) {
    const pid_t pid = fork();
    if (pid < 0) throw InputError("--jobs", "cannot start a process");
    if (pid == 0) {
      stop::restartInForkedWorker();
      int status = 0;
      try {
        for (std::size_t i = next->fetch_add(1); i < chosen.size(); i = next->fetch_add(1)) makeScene(chosen[i], args.output);
      } catch (const std::exception& e) {
        std::fprintf(stderr, "%s\n", errorLine(e.what()).c_str());
        status = 2;
      }
      std::fflush(nullptr);
      _exit(status);
    }
    children.push_back(pid);
  }
  int worst = 0;
  for (pid_t pid : children) {
    int status = 0;
    while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 2;
    worst = std::max(worst, code);
  }
  munmap(shared, sizeof(std::atomic<std::size_t>));
  return worst;
}

int runSynth(const SynthArgs& args) {
  if (args.jobs < 1) throw InputError("--jobs", "must be at least 1");
  const std::vector<synth::SceneEntry> chosen = chosenEntries(args);
  if (args.print) {
    for (const auto& e : chosen) std::printf("# %s\n%s\n", e.where.c_str(), e.yaml.c_str());
    return 0;
  }
  if (args.list) {
    for (const auto& e : chosen) {
      const synth::SceneSpec s = synth::realiseScene(e);
      std::printf("%s  (%s%s, %zu deformation%s)%s%s\n", s.name.c_str(), s.real_scan ? "real scan" : s.sampling == synth::Sampling::Exact ? "exact" : "scanner",
                  s.split.empty() ? "" : (", " + s.split).c_str(), s.deformations.size(), s.deformations.size() == 1 ? "" : "s",
                  s.description.empty() ? "" : "  ", s.description.c_str());
    }
    return 0;
  }
  sweepStaleTemporaries(args.output);  // scans a stopped synth left half-written
  if (args.jobs > 1 && chosen.size() > 1) return makeScenesInProcesses(chosen, args);
  log::Progress progress("synth", chosen.size());
  for (std::size_t i = 0; i < chosen.size(); ++i) {
    makeScene(chosen[i], args.output);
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
  cmd->add_option("--split", args->splits, "corpus specs: make only the scenes of this split (train, test, sealed); repeatable");
  cmd->add_option("--redraw", args->redraw_seed,
                  "corpus specs: a validation draw, the distributions drawn again from this seed, every scene train "
                  "(for checking a choice made on train without test or sealed; a seed whose scenes meet the corpus's own is refused)")
      ->check(CLI::Range(0LL, 1000000000000LL));
  cmd->add_option("--scenes", args->redraw_scenes, "with --redraw: how many scenes (default: as many as the corpus has)");
  cmd->add_option("-j,--jobs", args->jobs, "scenes made at the same time, each in its own process")->capture_default_str();
  cmd->add_flag("--list", args->list, "list the scans the specs describe and exit");
  cmd->add_flag("--print", args->print, "print each scan's spec as drawn (concrete YAML, e.g. a corpus scene) and exit");
  cmd->callback([args, &action] { action = [args] { return runSynth(*args); }; });
}

}  // namespace dingdent::app
