#include "dingdent/experiment/run_plan.h"

#include <fnmatch.h>

#include <algorithm>
#include <cstdlib>
#include <map>

#include "dingdent/common/error.h"
#include "dingdent/evaluation/ground_truth.h"

namespace dingdent::experiment {
namespace {
namespace fs = std::filesystem;
const std::string kTruthSuffix = ".truth.json";

fs::path scanBeside(const fs::path& truth_path, const std::string& name) {
  const fs::path dir = truth_path.parent_path();
  try {
    const evaluation::GroundTruth truth = evaluation::readGroundTruth(truth_path.string());
    if (!truth.scan.empty() && fs::exists(dir / truth.scan)) return dir / truth.scan;
  } catch (const std::exception&) {
    // a bad truth file fails its run later, with the reader's message
  }
  for (const char* ext : {".ply", ".pcd", ".obj", ".stl", ".xyz", ".txt"})
    if (fs::exists(dir / (name + ext))) return dir / (name + ext);
  return {};
}

std::string offsetLabel(const std::string& value) {
  const double v = std::strtod(value.c_str(), nullptr);
  if (v == 0.0) return "auto";
  return v > 0 ? "auto+" + value : "auto" + value;
}

std::string shortParameter(const std::string& parameter) {
  const auto dot = parameter.rfind('.');
  return dot == std::string::npos ? parameter : parameter.substr(dot + 1);
}
}  // namespace

bool SweepPoint::needsBase() const {
  return std::any_of(offset_from.begin(), offset_from.end(), [](const std::string& s) { return !s.empty(); });
}

std::vector<PlannedScan> findScans(const ScanSetSpec& set) {
  std::map<std::string, PlannedScan> found;
  for (const fs::path& p : set.paths) {
    std::error_code ec;
    fs::path dir = p;
    std::string pattern = "*";
    if (!fs::is_directory(p, ec)) {
      dir = p.parent_path();
      pattern = p.filename().string();
    }
    std::size_t matched = 0;
    if (fs::is_directory(dir, ec)) {
      for (const auto& entry : fs::directory_iterator(dir, ec)) {
        const std::string file = entry.path().filename().string();
        if (!entry.is_regular_file() || file.size() <= kTruthSuffix.size() ||
            file.compare(file.size() - kTruthSuffix.size(), kTruthSuffix.size(), kTruthSuffix) != 0)
          continue;
        const std::string name = file.substr(0, file.size() - kTruthSuffix.size());
        if (fnmatch(pattern.c_str(), name.c_str(), 0) != 0) continue;
        ++matched;
        found[name] = PlannedScan{name, entry.path(), scanBeside(entry.path(), name)};
      }
    }
    if (matched == 0)
      throw InputError("scan set " + set.name, p.string() + " holds no NAME.truth.json" +
                                                   (pattern == "*" ? std::string() : " matching " + pattern) +
                                                   " (make scans with dingdent synth)");
  }
  std::vector<PlannedScan> out;
  for (auto& [name, scan] : found) out.push_back(scan);
  return out;
}

RunPlan planExperiment(const ExperimentSpec& spec, const fs::path& output_dir) {
  RunPlan plan;
  for (const ScanSetSpec& set : spec.scan_sets) plan.scans.push_back(findScans(set));

  std::vector<SweepPoint> swept;
  for (const SweepSpec& sweep : spec.sweeps) {
    for (const SweepAxis& a : sweep.axes)
      if (std::find(plan.parameters.begin(), plan.parameters.end(), a.parameter) == plan.parameters.end())
        plan.parameters.push_back(a.parameter);
    // The grid, first axis slowest.
    std::vector<std::size_t> index(sweep.axes.size(), 0);
    while (true) {
      SweepPoint point;
      point.sweep = sweep.name;
      point.set = sweep.set;
      for (std::size_t i = 0; i < sweep.axes.size(); ++i) {
        const SweepAxis& a = sweep.axes[i];
        const std::string& v = a.values[index[i]];
        point.values.emplace_back(a.parameter, v);
        point.offset_from.push_back(a.offset_from);
        point.clamp.emplace_back(a.clamp_min.value_or(-1e300), a.clamp_max.value_or(1e300));
        const std::string shown = a.offset_from.empty() ? v : offsetLabel(v);
        point.label += (point.label.empty() ? "" : ", ") + shortParameter(a.parameter) + "=" + shown;
      }
      if (sweep.axes.size() == 1) {
        char* end = nullptr;
        const double x = std::strtod(point.values[0].second.c_str(), &end);
        if (end && *end == '\0' && !point.values[0].second.empty()) point.x = x;
      }
      point.folder = safeName(sweep.name + "__" + point.label);
      swept.push_back(point);
      std::size_t k = sweep.axes.size();
      while (k > 0 && ++index[k - 1] == sweep.axes[k - 1].values.size()) index[--k] = 0;
      if (k == 0) break;
    }
  }
  const bool need_base = swept.empty() || std::any_of(swept.begin(), swept.end(), [](const SweepPoint& p) { return p.needsBase(); });
  if (need_base) {
    SweepPoint base;
    base.label = "base";
    base.folder = "base";
    plan.points.push_back(base);
  }
  for (auto& p : swept) plan.points.push_back(p);

  for (std::size_t c = 0; c < spec.chains.size(); ++c) {
    std::map<std::pair<std::size_t, std::string>, std::size_t> base_runs;  // (set, scan) -> run index
    for (std::size_t p = 0; p < plan.points.size(); ++p) {
      for (std::size_t s = 0; s < spec.scan_sets.size(); ++s) {
        for (const PlannedScan& scan : plan.scans[s]) {
          PlannedRun run;
          run.chain = c, run.scan_set = s, run.point = p, run.scan = scan;
          run.dir = output_dir / "runs" / spec.chains[c].name / plan.points[p].folder / spec.scan_sets[s].name / scan.name;
          if (plan.points[p].needsBase()) run.base_run = base_runs.at({s, scan.name});
          if (need_base && p == 0) base_runs[{s, scan.name}] = plan.runs.size();
          plan.runs.push_back(run);
        }
      }
    }
  }
  return plan;
}

}  // namespace dingdent::experiment
