#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <sstream>

#include "dingdent/common/format.h"
#include "dingdent/common/log.h"
#include "dingdent/filters/panel_selection.h"
#include "dingdent/pipeline/outside.h"
#include "stage_support.h"

namespace dingdent::pipeline::stages {
namespace {

// Left-out components with fewer points are counted as stray points, not as surfaces.
constexpr std::size_t kSurfacePoints = 10;
// report.json lists this many of the largest left-out surfaces.
constexpr std::size_t kListedSurfaces = 5;

nlohmann::json componentJson(const filters::PanelComponent& c) {
  const Eigen::Vector3f e = c.extent();
  nlohmann::json j = {{"points", c.points},
                      {"extent_mm", {e.x(), e.y(), e.z()}},
                      {"centroid", {c.centroid.x(), c.centroid.y(), c.centroid.z()}}};
  if (c.mean_range > 0.0) {
    j["mean_range_mm"] = c.mean_range;
    j["solid_angle_sr"] = c.solid_angle;
  }
  return j;
}

std::string extentText(const filters::PanelComponent& c) {
  const Eigen::Vector3f e = c.extent();
  return fixed(e.x(), 0) + " x " + fixed(e.y(), 0) + " x " + fixed(e.z(), 0) + " mm";
}

// report.json's entry and the one log line: what was kept, what was left out and why.
void describe(const filters::PanelSelectionResult& r, RunContext& context) {
  std::size_t surfaces = 0, stray_points = 0;
  nlohmann::json listed = nlohmann::json::array();
  for (const auto& c : r.left_out) {
    if (c.points < kSurfacePoints) {
      stray_points += c.points;
      continue;
    }
    if (surfaces++ < kListedSurfaces) listed.push_back(componentJson(c));
  }
  auto& report = context.stageReport();
  report["decided_by"] = r.decided_by;
  report["tolerance_mm"] = r.tolerance_mm;
  report["max_tolerance_mm"] = r.max_tolerance_mm;
  report["kept"] = componentJson(r.kept);
  report["left_out_points"] = r.left_out_points;
  report["left_out_surfaces"] = surfaces;
  report["left_out_stray_points"] = stray_points;
  report["left_out_largest"] = listed;
  if (r.decided_by == "seed") report["seed_distance_mm"] = r.seed_distance_mm;
  report["joined_across_missing_data"] = r.joined.size();
  report["joined_points"] = r.joined_points;

  std::ostringstream os;
  os << "filters.panel: analysing " << r.kept.points << " points (" << extentText(r.kept) << ", " << r.decided_by << ")";
  if (!r.joined.empty())
    os << "; " << r.joined.size() << " piece" << (r.joined.size() == 1 ? "" : "s") << " (" << r.joined_points
       << " points) joined across gaps seen edge-on (missing data, not a border)";
  if (r.left_out_points == 0) {
    os << "; nothing left out";
  } else {
    os << "; left out " << r.left_out_points << " points: " << surfaces << " other surface" << (surfaces == 1 ? "" : "s");
    for (const auto& c : r.left_out)
      if (c.points >= kSurfacePoints) {
        os << " (the largest " << c.points << " points, " << extentText(c) << ")";
        break;
      }
    if (stray_points) os << " and " << stray_points << " stray points";
    os << " (mode: all analyses everything)";
  }
  log::info(os.str());
}

// No viewpoint was given, and the panel lies in front of a background: the scanner stood on
// the panel's side of it, which is the outside (docs/design.md, "Orientation").
void takeScannerSide(const Eigen::Vector3f& at, RunContext& context) {
  context.viewpoint = {at, kBackgroundSource};
  context.stageReport()["viewpoint_from_background"] = {at.x(), at.y(), at.z()};
  log::info(std::string("no viewpoint given: the outside faces away from the surface behind the panel, toward ") +
            pointText(at.x(), at.y(), at.z()) + " (use --viewpoint X,Y,Z to say otherwise)");
}

struct Panel {
  Parameters p;
  explicit Panel(const Parameters& params) : p(params) {}
  void run(RunContext& context) {
    requireCloud(context);
    if (p.getString("mode") == "all") {
      context.stageReport()["mode"] = "all";
      return;  // the cloud stays as it is
    }
    filters::PanelSelection selection;
    selection.setInputCloud(context.data.cloud);
    selection.setPointSpacing(context.pointSpacing());
    selection.setToleranceFactor(p.getDouble("tolerance_factor"));
    selection.setMaxLocalFactor(p.getDouble("max_local_factor"));
    selection.setFrontShare(p.getDouble("front_share"));
    selection.setMaxGap(p.getDouble("max_gap"));
    selection.setDropoutAngle(p.getDouble("dropout_angle"));
    selection.setViewpoint(context.viewpoint.position);
    if (!p.isAuto("seed")) selection.setSeed(p.getVector3("seed").cast<float>());
    const auto result = selection.compute();
    context.stageReport()["mode"] = "panel";
    describe(result, context);
    if (result.scanner_side && !context.viewpoint.position) takeScannerSide(*result.scanner_side, context);
    if (result.left_out_points == 0 && result.non_finite == 0) return;  // nothing to drop: no copy
    setCloud(context, result.panel, context.data.has_normals);
  }
};
}  // namespace

void registerFiltersPanel(StageRegistry& registry) {
  ParamSpec seed = ParamSpec::vector3("seed", {}, "a point x,y,z (mm) on the panel: its connected surface is kept "
                                                  "(dingdent run --panel); auto: the largest surface facing the scanner")
                       .orAuto();
  registry.add(makeStageInfo<Panel>(
      "filters.panel",
      "Keeps the panel: the largest connected surface facing the scanner, or the one holding the seed point; a wall "
      "behind, a neighbouring panel across a gap or a table's objects are left out and listed in the report "
      "(region growing over exact radius searches, reach from the local point spacing).",
      {ParamSpec::choice("mode", "panel", {"panel", "all"}, "panel: keep one connected surface; all: keep every point"),
       seed,
       ParamSpec::real("tolerance_factor", 1.5, "a point reaches its neighbours within this multiple of its local spacing "
                                                "(the distance to its 3rd nearest neighbour, at least the mean spacing)", 1, 100),
       ParamSpec::real("max_local_factor", 3.0, "the local spacing is at most this multiple of the mean spacing "
                                                "(so a stray point cannot bridge two surfaces)", 1, 100),
       ParamSpec::real("front_share", 0.2, "a nearer surface inside the largest one's outline, seen from the viewpoint, "
                                           "is the panel when it is at least this share of the largest one's size (solid angle)", 0, 1),
       ParamSpec::real("max_gap", 20.0, "mm: surfaces farther apart are never one panel; a larger surface is a background "
                                        "behind a nearer one (a wall) only when at least this far from it everywhere", 0, 1000),
       ParamSpec::real("dropout_angle", 70.0, "degrees: a gap narrower than max_gap is missing data, and the surfaces on "
                                              "both sides one panel, when a surface spanning it would be seen at this "
                                              "incidence or more (the scanner loses such points); 90 joins nothing", 0, 90)},
      bits(DataKind::Points), bits(DataKind::Points), true));
}

}  // namespace dingdent::pipeline::stages
