#include "dingdent/classification/deformation_bounds.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "dingdent/common/error.h"
#include "dingdent/common/log.h"
#include "dingdent/classification/certainty_model.h"
#include "dingdent/pipeline/certainty_model_file.h"
#include "dingdent/geometry/mesh_topology.h"
#include "stage_support.h"

namespace dingdent::pipeline::stages {
namespace {
// Two samples above half the depth tell a bell from a lone spike; but when the operator asks for
// deformations the scan samples too coarsely to give two (a 10 mm ding at 4 mm spacing has one
// sample on its upper half), asking for two would reject every one of them.
double autoFootprintPoints(double min_size_samples) {
  return min_size_samples > 0.0 && min_size_samples < 2.0 ? 1.0 : 2.0;
}

// The bounds from the operator's size range, overridden by the stage's parameters.
classification::DeformationBounds configureBounds(const Parameters& p, RunContext& context) {
  auto b = classification::DeformationBounds::fromSizeRange(context.min_size_mm, context.max_size_mm);
  b.min_diameter_mm = p.getDoubleOr("min_width", b.min_diameter_mm);
  b.max_diameter_mm = p.getDoubleOr("max_width", b.max_diameter_mm);
  b.min_depth_mm = p.getDoubleOr("min_depth", b.min_depth_mm);
  b.max_depth_mm = p.getDoubleOr("max_depth", b.max_depth_mm);
  b.min_area_mm2 = p.getDoubleOr("min_area", b.min_area_mm2);
  b.max_area_mm2 = p.getDoubleOr("max_area", b.max_area_mm2);
  b.min_depth_to_noise = p.getDouble("min_depth_to_noise");
  b.min_depth_to_surface_noise = p.getDouble("min_depth_to_scatter");
  b.min_compactness = p.getDouble("min_compactness");
  b.min_surround_coverage = p.getDouble("min_surround_coverage");
  b.min_footprint_fill = p.getDouble("min_footprint_fill");
  const double samples = minSizeSamples(context);
  b.min_footprint_points = static_cast<std::size_t>(p.isAuto("min_footprint_points") ? autoFootprintPoints(samples)
                                                                                     : static_cast<double>(p.getInt("min_footprint_points")));
  context.stageReport()["min_size_upper_half_samples"] = samples;
  if (samples > 0.0 && samples < 1.0) {
    // The operator should know: at this spacing the smallest deformation asked for is one
    // sample at most, which only the outlier filter tells from a stray point.
    std::ostringstream os;
    os.precision(2);
    os << "a " << context.min_size_mm << " mm deformation (--min-size) has " << samples
       << " samples on its upper half at this scan's spacing: the smallest ones are single samples, kept or "
          "dropped with the stray points; scan finer or raise --min-size";
    log::warn(os.str());
  }
  b.min_certainty = p.getDouble("min_certainty");
  b.max_steepness = p.getDouble("max_steepness");
  b.max_depth_to_height = p.getDouble("max_depth_to_width");
  return b;
}

// How a candidate of the operator's size is decided: by the certainty model's probability
// that it is real (the default), or by the hand-set shape bounds of DeformationBounds.
struct ProbabilityDecision {
  classification::CertaintyModel model;
  double min_probability = 0.5;
  double spacing_mm = 1.0, min_size_mm = 1.0;
  nlohmann::json evidence = nlohmann::json::array();  // every candidate the model saw

  // Sets the deformation's certainty to the probability; the reason when it is too low.
  std::string decide(const classification::SegmentMeasurement& m, report::Deformation& d) {
    const Eigen::VectorXd x = classification::measureEvidence(m, spacing_mm, min_size_mm);
    d.certainty = model.probability(x);
    evidence.push_back({{"id", d.id}, {"type", report::toString(d.type)}, {"centroid", {d.centroid.x(), d.centroid.y(), d.centroid.z()}},
                        {"probability", d.certainty}, {"width_mm", m.width_mm}, {"height_mm", m.height_mm},
                        {"x", std::vector<double>(x.data(), x.data() + x.size())}});
    if (d.certainty >= min_probability) return "";
    const std::size_t weakest = model.weakestEvidence(x);
    char text[240];
    std::snprintf(text, sizeof text, "probability %.2f that it is real, below %.2f (weakest evidence: %s %.2f)", d.certainty,
                  min_probability, model.features[weakest].c_str(), x(static_cast<Eigen::Index>(weakest)));
    return text;
  }
};

// The size bounds alone (the operator's range and what cannot be measured): a DeformationBounds
// with every shape and noise test switched off.
classification::DeformationBounds sizeBoundsOnly(const classification::DeformationBounds& b) {
  classification::DeformationBounds size;
  size.min_diameter_mm = b.min_diameter_mm, size.max_diameter_mm = b.max_diameter_mm;
  size.min_depth_mm = b.min_depth_mm, size.max_depth_mm = b.max_depth_mm;
  size.min_area_mm2 = b.min_area_mm2, size.max_area_mm2 = b.max_area_mm2;
  return size;
}

// A deformation no deeper than `floor_mm` (a multiple of the scanner's white noise as read,
// before any stage averaged points) is not told from that noise, however smooth the resampled
// mesh around it is: the voxel grid's and the smoothing's own patterns on a dense scan are
// such. Empty when it is deeper or the noise was not measured.
std::string withinScanNoise(const classification::SegmentMeasurement& m, double floor_mm, double scan_noise_mm) {
  if (!(floor_mm > 0.0) || m.depth_mm >= floor_mm) return "";
  char text[200];
  std::snprintf(text, sizeof text, "%.3f mm deep, less than %.1f x the scan's white noise %.3f mm (min_depth_to_scan_noise)",
                m.depth_mm, floor_mm / scan_noise_mm, scan_noise_mm);
  return text;
}

// A body panel's dent or ding is shallower than half its narrower extent (a cosine bell that
// deep has walls of 58 degrees; the corpus's true deformations read at most 0.45); a pocket, a
// hole, a step's corner or an emblem's wall is not. Read only where that extent spans
// kResolvedEdges mesh edges: a deformation sampled by a vertex or two (the chapter's 10 mm dings
// at 4 mm spacing) has the spacing's width, not its own. Empty when it passes or the bound is off.
constexpr double kResolvedEdges = 4.0;
std::string deeperThanWide(const classification::SegmentMeasurement& m, double max_ratio, double edge_mm) {
  const double narrower = m.height_mm > 0.0 ? m.height_mm : m.width_mm;
  if (!(max_ratio > 0.0) || narrower < kResolvedEdges * edge_mm || m.depth_mm <= max_ratio * narrower) return "";
  char text[240];
  std::snprintf(text, sizeof text,
                "%.2f mm deep, more than %.2f x its narrower extent %.1f mm: a pocket, a hole or a step's corner, not a "
                "dent in sheet metal (max_depth_to_extent)",
                m.depth_mm, max_ratio, narrower);
  return text;
}

const classification::SegmentMeasurement* measurementOf(const report::Deformation& d, const RunContext& context) {
  for (const auto& candidate : *context.data.measurements)
    if (candidate.id == d.id) return &candidate;
  return nullptr;
}

// Renumbers: the robot's list counts 1..n in order of certainty (the larger first among
// equals), once each deformation seen twice keeps only its better view.
void keepBestViews(report::DeformationList& kept, report::DeformationList& rejected) {
  std::stable_sort(kept.begin(), kept.end(), [](const auto& x, const auto& y) {
    return x.certainty != y.certainty ? x.certainty > y.certainty : x.area_mm2 > y.area_mm2;
  });
  const std::vector<long> duplicate_of = classification::findDuplicates(kept);
  report::DeformationList unique;
  std::vector<int> new_id(kept.size(), 0);
  for (std::size_t i = 0; i < kept.size(); ++i)
    if (duplicate_of[i] < 0) {
      unique.push_back(kept[i]);
      new_id[i] = static_cast<int>(unique.size());
      unique.back().id = new_id[i];
    }
  for (std::size_t i = 0; i < kept.size(); ++i)
    if (duplicate_of[i] >= 0) {
      rejected.push_back(kept[i]);
      rejected.back().reason = "the same deformation as #" + std::to_string(new_id[static_cast<std::size_t>(duplicate_of[i])]);
    }
  kept = std::move(unique);
}

classification::CertaintyModel certaintyModel(const Parameters& p) {
  return p.isAuto("certainty_model") ? builtinCertaintyModel() : readCertaintyModel(p.getString("certainty_model"));
}

ParamSpec certaintyModelParam() {
  return ParamSpec::text("certainty_model", "",
                         "YAML file of a certainty model (dingdent fit-certainty); auto: the built-in one, fitted on the "
                         "corpus's train split")
      .orAuto();
}

struct Bounds {
  Parameters p;
  explicit Bounds(const Parameters& params) : p(params) {}
  void run(RunContext& context) {
    if (!context.data.measurements || !context.data.deformations)
      throw InputError("classification.bounds", "needs classified segments");
    const auto bounds = configureBounds(p, context);
    const auto size_bounds = sizeBoundsOnly(bounds);
    // The model was fitted on classification.weighted's measurements: it decides those.
    const bool by_probability = p.getString("decision") == "probability";
    // Samples across a candidate are counted in mesh edges: the classification measured it on
    // the mesh, which a mesh input has without any cloud.
    const double edge = context.data.mesh ? geometry::meanEdgeLength(*context.data.mesh) : 0.0;
    ProbabilityDecision probability{by_probability ? certaintyModel(p) : classification::CertaintyModel{},
                                    p.getDouble("min_probability"), edge, context.min_size_mm};
    const double noise_floor_mm = p.getDouble("min_depth_to_scan_noise") * context.scan_noise_mm;
    const double max_depth_to_extent = p.getDouble("max_depth_to_extent");
    context.stageReport()["scan_noise_mm"] = context.scan_noise_mm;
    auto kept = std::make_shared<report::DeformationList>();
    auto rejected = std::make_shared<report::DeformationList>(*context.data.rejected);
    for (auto d : *context.data.deformations) {
      const classification::SegmentMeasurement* m = measurementOf(d, context);
      const bool model_decides = by_probability && m && m->weighted;
      std::string reason = !m ? std::string("not measured") : (model_decides ? size_bounds : bounds).rejectionReason(*m);
      if (reason.empty()) reason = withinScanNoise(*m, noise_floor_mm, context.scan_noise_mm);
      if (reason.empty()) reason = deeperThanWide(*m, max_depth_to_extent, edge);
      if (reason.empty() && model_decides) reason = probability.decide(*m, d);
      if (reason.empty()) {
        kept->push_back(d);
      } else {
        rejected->push_back(d);
        rejected->back().reason = reason;
      }
    }
    keepBestViews(*kept, *rejected);
    auto& report = context.stageReport();
    report["decision"] = p.getString("decision");
    if (by_probability) report["evidence"] = {{"features", classification::evidenceNames()}, {"candidates", probability.evidence}};
    report["min_width_mm"] = bounds.min_diameter_mm;
    report["max_width_mm"] = bounds.max_diameter_mm;
    report["max_depth_mm"] = bounds.max_depth_mm;
    report["max_area_mm2"] = bounds.max_area_mm2;
    report["kept"] = kept->size();
    report["rejected"] = rejected->size();
    context.data.deformations = kept;
    context.data.rejected = rejected;
  }
};
}  // namespace

void registerClassificationBounds(StageRegistry& registry) {
  registry.add(makeStageInfo<Bounds>(
      "classification.bounds",
      "Keeps the deformations of the size asked for that are more likely real than not; moves the rest to report.json's "
      "\"rejected\" with the reason. Size bounds default from the operator's size range; certainty is the probability "
      "that a deformation is real, from the certainty model (config/models/certainty.yaml, fitted on the corpus's train split).",
      {ParamSpec::choice("decision", "probability", {"probability", "bounds"},
                         "probability: the size bounds, then the certainty model's probability (classification.weighted's "
                         "measurements); bounds: the size bounds and every shape and noise bound below, certainty as measured"),
       certaintyModelParam(),
       ParamSpec::real("min_probability", 0.5, "lowest probability of being real kept (decision: probability)", 0, 1),
       ParamSpec::realAuto("min_width", "smallest footprint width (mm); auto: 0.7 x --min-size", 0, 1e6),
       ParamSpec::realAuto("max_width", "largest footprint width (mm), read at half depth; auto: 1.3 x --max-size (a hammer blow of the largest size reads 1.25 x)", 0, 1e6),
       ParamSpec::realAuto("min_depth", "smallest depth (mm); auto: 0", 0, 1e6),
       ParamSpec::realAuto("max_depth", "largest depth (mm); auto: --max-size", 0, 1e6),
       ParamSpec::realAuto("min_area", "smallest segment area (mm2); auto: 0", 0, 1e12),
       ParamSpec::realAuto("max_area", "largest segment area (mm2); auto: 4 x --max-size^2", 0, 1e12),
       ParamSpec::real("min_depth_to_scan_noise", 2.0,
                       "shallowest depth kept, in sigmas of the scanner's white noise as read off the input (before any "
                       "stage averaged points; 0: no floor): two sigmas hold 95% of single samples",
                       0, 1000),
       ParamSpec::real("max_depth_to_extent", 0.5,
                       "deepest deformation kept, as a share of its narrower extent, where that extent spans at least 4 "
                       "mesh edges (deeper: a pocket, a hole or a step's corner; 0: no bound)",
                       0, 1000),
       ParamSpec::real("min_depth_to_noise", 5.0, "decision: bounds only; depth must exceed this many noise sigmas of the surrounding surface", 0, 1000),
       ParamSpec::real("min_depth_to_scatter", 5.0,
                       "decision: bounds only; depth must also exceed this many robust sigmas of the unsmoothed mesh around it (classification.weighted)", 0, 1000),
       ParamSpec::real("min_compactness", 0.3, "decision: bounds only; smallest ratio of footprint height to width (lines are thin)", 0, 1),
       ParamSpec::real("min_surround_coverage", 0.9,
                       "decision: bounds only; share of the 12 directions around a segment that must hold scanned surface (0 keeps segments on the scan's border)", 0, 1),
       ParamSpec::integerAuto("min_footprint_points",
                           "decision: bounds only; fewest mesh points above half the depth (classification.weighted); auto: 2, or 1 where a "
                           "--min-size bell's half-depth disc holds fewer than 2 of the mesh's points",
                           0, 1000000),
       ParamSpec::real("min_footprint_fill", 0.4,
                       "decision: bounds only; share of the ellipse spanned by the half-depth footprint that its points must cover (classification.weighted; "
                       "a bowl fills it, a ragged path of noise does not)", 0, 1),
       ParamSpec::real("min_certainty", 0.75, "decision: bounds only; lowest certainty kept (0.5: either type equally likely)", 0, 1),
       ParamSpec::real("max_depth_to_width", 0.25, "decision: bounds only; deepest dent kept, as a share of the footprint's narrower extent (a pocket is deeper; dings may be spikes)", 0, 1e9),
       ParamSpec::real("max_steepness", 3.5,
                       "decision: bounds only; steepest walls kept, as a multiple of a cosine bell's of the same depth and narrower width "
                       "(classification.weighted; design recesses and steps have walls, dents do not)", 0, 1e9)},
      bits(DataKind::Deformations), bits(DataKind::Deformations), false));
}

}  // namespace dingdent::pipeline::stages
