// filters::PanelSelection and the filters.panel stage: the panel is kept, the background is
// left out and named.
#include <gtest/gtest.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cmath>
#include <limits>
#include <random>

#include "dingdent/common/error.h"
#include "dingdent/filters/panel_selection.h"
#include "dingdent/pipeline/chain.h"
#include "dingdent/pipeline/chain_runner.h"
#include "dingdent/pipeline/outside.h"
#include "dingdent/pipeline/run_context.h"

using namespace dingdent;

namespace {

// A jittered grid of points over [x0, x0 + w] x [y0, y0 + h] at height z (spacing step):
// jitter and noise make the spacing uneven, as a scan's is.
void addSheet(Cloud& cloud, float x0, float y0, float w, float h, float z, float step, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> jitter(-0.2f * step, 0.2f * step);
  std::normal_distribution<float> noise(0.0f, 0.02f);
  for (float y = y0; y <= y0 + h; y += step)
    for (float x = x0; x <= x0 + w; x += step) {
      pcl::PointNormal p{};
      p.x = x + jitter(rng);
      p.y = y + jitter(rng);
      p.z = z + noise(rng);
      cloud.push_back(p);
    }
}

filters::PanelSelectionResult select(const CloudPtr& cloud, std::optional<Eigen::Vector3f> viewpoint = {},
                                     std::optional<Eigen::Vector3f> seed = {}) {
  filters::PanelSelection selection;
  selection.setInputCloud(cloud);
  selection.setViewpoint(viewpoint);
  selection.setSeed(seed);
  return selection.compute();
}

bool allWithinX(const Cloud& cloud, float lo, float hi) {
  for (const auto& p : cloud)
    if (p.x < lo || p.x > hi) return false;
  return true;
}

// The wall points a panel over [0, w] x [0, h] at z = 0 hides from the viewpoint are left out.
void addVisibleWall(Cloud& cloud, const Cloud& wall, float w, float h, const Eigen::Vector3f& viewpoint) {
  for (const auto& p : wall) {
    const Eigen::Vector3f q = p.getVector3fMap();
    const float t = (0.0f - q.z()) / (viewpoint.z() - q.z());
    const Eigen::Vector3f hit = q + t * (viewpoint - q);
    if (hit.x() >= 0 && hit.x() <= w && hit.y() >= 0 && hit.y() <= h) continue;
    cloud.push_back(p);
  }
}

// A 200 x 150 mm panel at z = 0 (1 mm spacing) and the part of a wall 150 mm behind it over
// [wx, wx + ww] x [wy, wy + wh] that the viewpoint (100, 75, 600) sees around the panel.
CloudPtr panelBeforeWall(float wx, float wy, float ww, float wh, float wall_step, unsigned seed) {
  auto cloud = std::make_shared<Cloud>();
  addSheet(*cloud, 0, 0, 200, 150, 0, 1.0f, seed);
  Cloud wall;
  addSheet(wall, wx, wy, ww, wh, -150, wall_step, seed + 1);
  addVisibleWall(*cloud, wall, 200, 150, Eigen::Vector3f(100, 75, 600));
  return cloud;
}
std::size_t panelSheetPoints() {
  Cloud sheet;
  addSheet(sheet, 0, 0, 200, 150, 0, 1.0f, 1);
  return sheet.size();
}

}  // namespace

TEST(PanelSelection, PanelInFrontOfALargerWallIsKept) {
  // The wall is 150 mm behind and larger than the panel in points and in solid angle; the
  // panel hides the part of it behind it, as a scanner sees it.
  const auto cloud = panelBeforeWall(-250, -200, 700, 550, 2.0f, 1);
  const std::size_t panel_points = panelSheetPoints();
  const Eigen::Vector3f viewpoint(100, 75, 600);
  const auto r = select(cloud, viewpoint);
  ASSERT_EQ(r.panel->size(), panel_points);
  EXPECT_EQ(r.decided_by, "in front of the largest");
  for (const auto& p : *r.panel) EXPECT_NEAR(p.z, 0.0f, 0.2f);
  ASSERT_EQ(r.left_out.size(), 1u);
  EXPECT_GT(r.left_out[0].points, r.kept.points);  // the wall had more points
  EXPECT_EQ(r.left_out_points, cloud->size() - panel_points);
  EXPECT_NEAR(r.left_out[0].extent().x(), 700.0f, 2.0f);
}

TEST(PanelSelection, ALargerFarBackgroundLosesToTheNearPanelSeenFromTheScanner) {
  // More points far away (a wall at 2 m in the table scene) look smaller than the panel.
  auto cloud = std::make_shared<Cloud>();
  addSheet(*cloud, 0, 0, 100, 100, 0, 1.0f, 3);
  const std::size_t near_points = cloud->size();
  addSheet(*cloud, 300, 0, 300, 100, -1500, 1.0f, 4);
  const auto r = select(cloud, Eigen::Vector3f(50, 50, 500));
  EXPECT_EQ(r.decided_by, "largest");
  ASSERT_EQ(r.kept.points, near_points);
  EXPECT_TRUE(allWithinX(*r.panel, -1, 101));
  // Without a viewpoint, size is the number of points: the other one.
  EXPECT_EQ(select(cloud).kept.points, cloud->size() - near_points);
}

TEST(PanelSelection, NeighbourAcrossAGapIsLeftOutAndASeedPicksIt) {
  // A 4 mm gap at 1 mm spacing (wider than 1.5 x the local spacing), the neighbour 60 mm wide.
  auto cloud = std::make_shared<Cloud>();
  addSheet(*cloud, 0, 0, 200, 150, 0, 1.0f, 5);
  addSheet(*cloud, 204, 0, 60, 150, 0.5f, 1.0f, 6);
  const auto r = select(cloud, Eigen::Vector3f(100, 75, 600));
  EXPECT_EQ(r.decided_by, "largest");
  EXPECT_TRUE(allWithinX(*r.panel, -1, 201));
  ASSERT_EQ(r.left_out.size(), 1u);
  EXPECT_NEAR(r.left_out[0].extent().x(), 60.0f, 1.0f);
  // The seam faces the scanner as the panels do: a real gap, not missing data.
  EXPECT_TRUE(r.joined.empty());

  const auto seeded = select(cloud, Eigen::Vector3f(100, 75, 600), Eigen::Vector3f(230, 70, 3));
  EXPECT_EQ(seeded.decided_by, "seed");
  EXPECT_TRUE(allWithinX(*seeded.panel, 203, 265));
  EXPECT_EQ(seeded.kept.points, r.left_out[0].points);
  EXPECT_NEAR(seeded.seed_distance_mm, 3.0, 1.0);
  // The kept points are the input's, in input order.
  for (std::size_t k = 1; k < seeded.indices.size(); ++k) EXPECT_LT(seeded.indices[k - 1], seeded.indices[k]);
  EXPECT_EQ((*seeded.panel)[0].x, (*cloud)[static_cast<std::size_t>(seeded.indices[0])].x);
}


TEST(PanelSelection, AWallSeenOnlyOnTwoSidesOfThePanelIsStillBehindIt) {
  // The panel stands before the wall's corner: the wall shows left of it and below it only
  // (the scan's frame clips the rest), yet it is 150 mm behind: the background.
  const auto cloud = panelBeforeWall(-300, -250, 450, 350, 1.5f, 21);
  const std::size_t panel_points = panelSheetPoints();
  const Eigen::Vector3f viewpoint(100, 75, 600);
  const auto r = select(cloud, viewpoint);
  EXPECT_EQ(r.decided_by, "in front of the largest");
  EXPECT_EQ(r.kept.points, panel_points);
}

TEST(PanelSelection, ANearerNeighbourAtThePanelsCornerIsNotTakenForThePanel) {
  // An L-shaped panel holds a neighbour 2 mm proud of it across a 5 mm seam in its corner: the
  // panel shows on two sides of the neighbour, as a wall would, but it is not behind it.
  auto cloud = std::make_shared<Cloud>();
  addSheet(*cloud, 0, 0, 200, 150, 0, 1.0f, 23);
  addSheet(*cloud, 201, 0, 64, 25, 0, 1.0f, 24);
  const std::size_t panel_points = cloud->size();
  addSheet(*cloud, 205, 30, 60, 120, 2.0f, 1.0f, 25);
  const auto r = select(cloud, Eigen::Vector3f(235, 90, 600));
  EXPECT_EQ(r.decided_by, "largest");
  EXPECT_EQ(r.kept.points, panel_points);
  // Told apart only by the distance: with max_gap 0, anything seen around is "behind".
  filters::PanelSelection no_gap;
  no_gap.setInputCloud(cloud);
  no_gap.setViewpoint(Eigen::Vector3f(235, 90, 600));
  no_gap.setMaxGap(0.0);
  EXPECT_EQ(no_gap.compute().decided_by, "in front of the largest");
}

TEST(PanelSelection, APanelSplitWhereItTurnedAwayFromTheScannerIsOnePanel) {
  // A crease's far wall, 3 mm down over 3 mm across, seen edge-on from the viewpoint: its
  // points are lost and the panel falls into two pieces 4.2 mm apart (beyond the 1.5 mm
  // reach). A surface spanning the gap would face the scanner at 90 degrees: missing data.
  auto cloud = std::make_shared<Cloud>();
  addSheet(*cloud, 0, 0, 100, 150, 0, 1.0f, 26);
  addSheet(*cloud, 103, 0, 97, 150, -3.0f, 1.0f, 27);
  const Eigen::Vector3f viewpoint(101.5f - 420.0f, 75, -1.5f + 420.0f);  // along the gap's chord
  const auto r = select(cloud, viewpoint);
  EXPECT_EQ(r.kept.points, cloud->size());
  ASSERT_EQ(r.joined.size(), 1u);
  EXPECT_EQ(r.joined_points, r.joined[0].points);
  EXPECT_TRUE(r.left_out.empty());
  // With joining off (90 degrees), or without a viewpoint, the pieces stay apart.
  filters::PanelSelection apart;
  apart.setInputCloud(cloud);
  apart.setViewpoint(viewpoint);
  apart.setDropoutAngle(90.0);
  EXPECT_LT(apart.compute().kept.points, cloud->size());
  EXPECT_LT(select(cloud).kept.points, cloud->size());
  // Seen from straight above, the same gap faces the scanner: a real gap, left out.
  EXPECT_TRUE(select(cloud, Eigen::Vector3f(100, 75, 600)).joined.empty());
}

TEST(PanelSelection, ASparsePatchStaysPartOfThePanel) {
  // A quarter of the points kept over a 40 mm patch: its spacing is twice the panel's, and
  // the local reach follows it, so the patch is not cut off (it would be with one fixed
  // tolerance of 1.5 x the mean spacing).
  auto dense = std::make_shared<Cloud>();
  addSheet(*dense, 0, 0, 200, 150, 0, 1.0f, 7);
  auto cloud = std::make_shared<Cloud>();
  std::mt19937 rng(8);
  std::uniform_real_distribution<float> u(0, 1);
  for (const auto& p : *dense) {
    const bool in_patch = std::hypot(p.x - 100, p.y - 75) < 20;
    if (!in_patch || u(rng) < 0.25f) cloud->push_back(p);
  }
  const auto r = select(cloud, Eigen::Vector3f(100, 75, 600));
  EXPECT_EQ(r.kept.points, cloud->size());
  EXPECT_EQ(r.decided_by, "single surface");
  // The same with one fixed tolerance (no local reach) cuts the patch into pieces.
  filters::PanelSelection fixed;
  fixed.setInputCloud(cloud);
  fixed.setMaxLocalFactor(1.0);
  EXPECT_LT(fixed.compute().kept.points, cloud->size());
}

TEST(PanelSelection, OneSurfaceOrAnEmptyCloudKeepsEverything) {
  auto cloud = std::make_shared<Cloud>();
  addSheet(*cloud, 0, 0, 100, 80, 0, 0.5f, 9);
  pcl::PointNormal nan{};
  nan.x = nan.y = nan.z = std::numeric_limits<float>::quiet_NaN();
  cloud->push_back(nan);
  const auto r = select(cloud, Eigen::Vector3f(50, 40, 300));
  EXPECT_EQ(r.decided_by, "single surface");
  EXPECT_EQ(r.kept.points, cloud->size() - 1);
  EXPECT_EQ(r.non_finite, 1u);
  EXPECT_TRUE(r.left_out.empty());
  EXPECT_EQ(r.left_out_points, 0u);

  const auto empty = select(std::make_shared<Cloud>());
  EXPECT_EQ(empty.decided_by, "empty");
  EXPECT_TRUE(empty.panel->empty());
  EXPECT_THROW(filters::PanelSelection().compute(), InputError);
}

// Without a viewpoint, a surface behind the panel says where the scanner stood: on the
// panel's side of it. Whether the background has more points than the panel (a wall seen
// around it) or fewer (seen from farther or obliquely), the panel is kept, and the scanner's
// side is the panel's side away from the wall; mirrored, the other side.
TEST(PanelSelection, WithoutAViewpointAWallBehindThePanelSaysWhereTheScannerStood) {
  const std::size_t panel_points = panelSheetPoints();
  for (float wall_step : {2.0f, 4.0f}) {  // the wall with more points than the panel, then fewer
    SCOPED_TRACE(wall_step);
    const auto cloud = panelBeforeWall(-250, -200, 700, 550, wall_step, 1);
    const auto r = select(cloud);
    ASSERT_EQ(r.panel->size(), panel_points);
    EXPECT_NE(r.decided_by.find("in front of a background"), std::string::npos) << r.decided_by;
    ASSERT_TRUE(r.scanner_side.has_value());
    EXPECT_GT(r.scanner_side->z(), 100.0f) << "the wall is at z = -150, the panel at 0: the scanner on +z";

    auto mirrored = std::make_shared<Cloud>(*cloud);
    for (auto& p : *mirrored) p.z = -p.z;
    const auto m = select(mirrored);
    ASSERT_TRUE(m.scanner_side.has_value());
    EXPECT_LT(m.scanner_side->z(), -100.0f);
    // Given a viewpoint, that decides; the background is not read for it.
    EXPECT_FALSE(select(cloud, Eigen::Vector3f(100, 75, 600)).scanner_side.has_value());
  }
}

// A neighbour across a seam straddles the panel's plane and is nearer than max_gap; a far
// surface beside the panel is not seen around it: neither says where the scanner was.
TEST(PanelSelection, ANeighbourOrASurfaceBesideThePanelSaysNothingOfTheScanner) {
  auto neighbour = std::make_shared<Cloud>();
  addSheet(*neighbour, 0, 0, 200, 150, 0, 1.0f, 5);
  addSheet(*neighbour, 204, 0, 60, 150, 0.5f, 1.0f, 6);
  EXPECT_FALSE(select(neighbour).scanner_side.has_value());
  auto beside = std::make_shared<Cloud>();
  addSheet(*beside, 0, 0, 100, 100, 0, 1.0f, 3);
  addSheet(*beside, 300, 0, 300, 100, -1500, 1.0f, 4);
  EXPECT_FALSE(select(beside).scanner_side.has_value());
}

namespace {
pipeline::RunContext contextWith(const CloudPtr& cloud) {
  pipeline::RunContext context;
  context.input_path = "scan.ply";
  context.data.cloud = cloud;
  context.viewpoint.position = Eigen::Vector3f(100, 75, 600);
  context.viewpoint.source = "--viewpoint";
  return context;
}
}  // namespace

TEST(PanelStage, ReportNamesWhatWasLeftOutAndModeAllKeepsEverything) {
  auto cloud = std::make_shared<Cloud>();
  addSheet(*cloud, 0, 0, 200, 150, 0, 1.0f, 10);
  addSheet(*cloud, 205, 0, 50, 150, 0, 1.0f, 11);
  const std::size_t all = cloud->size();

  auto context = contextWith(cloud);
  const auto records = runChain(pipeline::loadChainText("- type: filters.panel\n", "c.yaml"), context, false);
  ASSERT_EQ(records.size(), 1u);
  const auto& report = records[0].extra;
  EXPECT_EQ(report["mode"], "panel");
  EXPECT_EQ(report["decided_by"], "largest");
  EXPECT_EQ(report["left_out_surfaces"], 1);
  EXPECT_EQ(report["left_out_points"].get<std::size_t>() + report["kept"]["points"].get<std::size_t>(), all);
  ASSERT_EQ(report["left_out_largest"].size(), 1u);
  EXPECT_NEAR(report["left_out_largest"][0]["extent_mm"][0].get<double>(), 50.0, 1.0);
  EXPECT_GT(report["tolerance_mm"].get<double>(), 0.0);
  EXPECT_EQ(report["joined_across_missing_data"], 0);  // the seam faces the scanner
  EXPECT_LT(context.data.cloud->size(), all);

  auto everything = contextWith(cloud);
  runChain(pipeline::loadChainText("- type: filters.panel\n  mode: all\n", "c.yaml"), everything, false);
  EXPECT_EQ(everything.data.cloud->size(), all);

  auto seeded = contextWith(cloud);
  const auto seeded_records =
      runChain(pipeline::loadChainText("- type: filters.panel\n  seed: [230, 70, 0]\n", "c.yaml"), seeded, false);
  EXPECT_EQ(seeded_records[0].extra["decided_by"], "seed");
  EXPECT_EQ(seeded.data.cloud->size(), report["left_out_points"].get<std::size_t>());
}

// The stage: with no viewpoint in the context, a background behind the panel becomes it,
// named as the evidence (report.json's viewpoint_source), and the report says where.
TEST(PanelStage, WithoutAViewpointTheBackgroundDecidesTheOutside) {
  pipeline::RunContext context;
  context.input_path = "scan.ply";
  context.data.cloud = panelBeforeWall(-250, -200, 700, 550, 2.0f, 1);
  runChain(pipeline::loadChainText("- type: filters.panel\n", "c.yaml"), context, false);
  ASSERT_TRUE(context.viewpoint.position.has_value());
  EXPECT_EQ(context.viewpoint.source, pipeline::kBackgroundSource);
  EXPECT_GT(context.viewpoint.position->z(), 100.0f);
  EXPECT_EQ(context.data.cloud->size(), panelSheetPoints());
}
