// Snapshots, plots and the height profile of a known run (a grid panel with a dent and a ding).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

#include "dingdent/common/error.h"
#include "dingdent/viz/colors.h"
#include "dingdent/viz/height_profile.h"
#include "dingdent/viz/histogram_plot.h"
#include "dingdent/viz/inspection_viewer.h"
#include "dingdent/viz/profile_plot.h"
#include "dingdent/viz/snapshot.h"
#include "viz_test_support.h"

namespace dingdent::test {
namespace {

// How many pixels in a (2r+1)^2 window around (col, row) are within tol of the colour.
int matching(const Png& png, Eigen::Vector2d at, const viz::Rgb& color, int r = 2, int tol = 40) {
  const auto want = viz::toBytes(color);
  const int col = static_cast<int>(std::lround(at.x())), row = static_cast<int>(std::lround(at.y()));
  return png.countNear({want[0], want[1], want[2]}, tol, col - r, row - r, col + r, row + r);
}

TEST(KnownRun, HasOneDentAndOneDingAndAMeshWithS) {
  auto run = knownRun();
  ASSERT_EQ(run->keptCount(), 2u) << run->report.dump(1);
  int dings = 0, dents = 0;
  for (const auto& d : run->deformations)
    if (d.kept) (d.d.type == report::DeformationType::Ding ? dings : dents) += 1;
  EXPECT_EQ(dings, 1);
  EXPECT_EQ(dents, 1);
  ASSERT_TRUE(run->mesh);
  EXPECT_EQ(run->vertex_s.size(), run->mesh->vertices.size());
  ASSERT_TRUE(run->analysis);
  EXPECT_EQ(run->analysis->histogram_counts.size(), 256u);
  EXPECT_GT(run->analysis->threshold, 0.0);
}

TEST(Snapshot, OverviewIsNotBlankHasTheSizeAndEachDeformationsColourAtItsPosition) {
  DINGDENT_REQUIRE_DISPLAY();
  auto run = knownRun();
  viz::SnapshotRenderer renderer;
  renderer.setInputRun(run);
  renderer.setSize(960, 600);
  const Png png = decodePng(renderer.renderPng());
  ASSERT_EQ(png.width, 960);
  ASSERT_EQ(png.height, 600);
  // Not blank: many different colours, not one background.
  std::set<int> colours;
  for (int row = 0; row < png.height; row += 7)
    for (int col = 0; col < png.width; col += 7) {
      const auto c = png.at(col, row);
      colours.insert((c[0] / 8) << 10 | (c[1] / 8) << 5 | (c[2] / 8));
    }
  EXPECT_GT(colours.size(), 60u);
  // The surface coloured by s is there: some pixels carry the low end of the ramp.
  int smooth = 0;
  for (int row = 0; row < png.height; row += 3)
    for (int col = 0; col < png.width; col += 3) smooth += matching(png, {col, row}, viz::rampColor(0.35), 0, 60);
  EXPECT_GT(smooth, 100);
  for (const auto& item : run->deformations) {
    if (!item.kept) continue;
    bool in_front = false;
    const Eigen::Vector2d at = viz::InspectionScene::project(renderer.camera(), png.width, png.height, item.d.centroid, &in_front);
    ASSERT_TRUE(in_front);
    ASSERT_GT(at.x(), 0);
    ASSERT_LT(at.x(), png.width);
    ASSERT_GT(at.y(), 0);
    ASSERT_LT(at.y(), png.height);
    EXPECT_GE(matching(png, at, viz::deformationColor(item.d.type)), 15)
        << "deformation " << item.d.id << " (" << report::toString(item.d.type) << ") at pixel " << at.transpose()
        << " has colour " << png.at(static_cast<int>(at.x()), static_cast<int>(at.y()))[0] << ","
        << png.at(static_cast<int>(at.x()), static_cast<int>(at.y()))[1] << ","
        << png.at(static_cast<int>(at.x()), static_cast<int>(at.y()))[2];
  }
}

TEST(Snapshot, CloseUpCentresTheDeformation) {
  DINGDENT_REQUIRE_DISPLAY();
  auto run = knownRun();
  viz::SnapshotRenderer renderer;
  renderer.setInputRun(run);
  renderer.setSize(640, 480);
  for (const auto& item : run->deformations) {
    if (!item.kept) continue;
    renderer.setDeformation(item.d.id);
    const Png png = decodePng(renderer.renderPng());
    ASSERT_EQ(png.width, 640);
    ASSERT_EQ(png.height, 480);
    EXPECT_GE(matching(png, {320, 240}, viz::deformationColor(item.d.type), 3), 30) << "deformation " << item.d.id;
  }
  renderer.setDeformation(99);
  EXPECT_THROW(renderer.renderPng(), InputError);
}

TEST(Snapshot, WithoutADisplayIsAnInputErrorNotACrash) {
  auto run = knownRun();
  const char* old = std::getenv("DISPLAY");
  const std::string saved = old ? old : "";
  ::unsetenv("DISPLAY");
  viz::SnapshotRenderer renderer;
  renderer.setInputRun(run);
  EXPECT_THROW(renderer.renderPng(), InputError);
  viz::HistogramPlot plot;
  plot.setAnalysis(*run->analysis);
  EXPECT_THROW(plot.renderPng(), InputError);
  if (old) ::setenv("DISPLAY", saved.c_str(), 1);
}

TEST(Plots, HistogramPngHasTheSizeAskedFor) {
  DINGDENT_REQUIRE_DISPLAY();
  auto run = knownRun();
  TempDir dir;
  viz::HistogramPlot plot;
  plot.setAnalysis(*run->analysis);
  plot.setSize(900, 420);
  plot.render(dir / "histogram.png");
  ASSERT_TRUE(std::filesystem::exists(dir / "histogram.png"));
  const Png png = readPng(dir / "histogram.png");
  EXPECT_EQ(png.width, 900);
  EXPECT_EQ(png.height, 420);
  // The threshold line is drawn in its colour somewhere.
  int red = 0;
  for (int row = 0; row < png.height; ++row)
    for (int col = 0; col < png.width; ++col) red += matching(png, {col, row}, viz::thresholdColor(), 0, 30);
  EXPECT_GT(red, 50);
}

TEST(Plots, ProfilePngHasTheSizeAskedFor) {
  DINGDENT_REQUIRE_DISPLAY();
  auto run = knownRun();
  const auto& d = run->deformations.front().d;
  viz::HeightProfile hp;
  hp.setInputMesh(run->mesh);
  hp.setDeformation(d);
  viz::HeightProfileResult r;
  hp.compute(r);
  viz::ProfilePlot plot;
  plot.setProfile(r);
  plot.setDeformation(d);
  plot.setSize(700, 400);
  const Png png = decodePng(plot.renderPng());
  EXPECT_EQ(png.width, 700);
  EXPECT_EQ(png.height, 400);
}

TEST(HeightProfile, ReachesTheReportedDepthOnTheDecidingSideAndIsFlatOutside) {
  auto run = knownRun();
  for (const auto& item : run->deformations) {
    if (!item.kept) continue;
    const auto& d = item.d;
    viz::HeightProfile hp;
    hp.setInputMesh(run->mesh);
    hp.setDeformation(d);
    viz::HeightProfileResult r;
    hp.compute(r);
    ASSERT_GT(r.samples.size(), 100u);
    const double side = d.type == report::DeformationType::Ding ? 1.0 : -1.0;
    EXPECT_NEAR(r.extreme(), side * d.depth_mm, 0.15 * d.depth_mm) << "deformation " << d.id;
    EXPECT_NEAR(r.samples.front().height, 0.0, 0.1);
    EXPECT_NEAR(r.samples.back().height, 0.0, 0.1);
    EXPECT_NEAR(r.direction.norm(), 1.0, 1e-9);
    EXPECT_NEAR(r.direction.dot(r.normal), 0.0, 1e-6);
  }
}

TEST(ImageSize, ParsesAndRejects) {
  EXPECT_EQ(viz::parseImageSize("800x600", "--size"), std::make_pair(800, 600));
  for (const char* bad : {"800", "x600", "800x", "10x10", "800x600x3", "axb", "99999x100"})
    EXPECT_THROW(viz::parseImageSize(bad, "--size"), InputError) << bad;
}

}  // namespace
}  // namespace dingdent::test

namespace dingdent::test {
namespace {

TEST(Viewer, KeyNFliesToTheFirstDeformationAndTheKeyHelpIsShown) {
  DINGDENT_REQUIRE_DISPLAY();
  auto run = knownRun();
  TempDir dir;
  {
    viz::InspectionViewer viewer;
    viewer.setInputRun(run);
    viewer.setWindowSize(800, 500);
    viewer.setScript({}, dir / "start.png");
    viewer.spin();
  }
  {
    viz::InspectionViewer viewer;
    viewer.setInputRun(run);
    viewer.setWindowSize(800, 500);
    viewer.setScript({"n"}, dir / "first.png");
    viewer.spin();
  }
  const Png start = readPng(dir / "start.png"), first = readPng(dir / "first.png");
  ASSERT_EQ(first.width, 800);
  ASSERT_EQ(first.height, 500);
  // After n the camera looks at deformation 1's centroid: its mark fills the centre.
  const auto& d1 = run->deformations[static_cast<std::size_t>(run->findKept(1))].d;
  EXPECT_GE(matching(first, {400, 250}, viz::deformationColor(d1.type), 3), 30);
  EXPECT_LT(matching(start, {400, 250}, viz::deformationColor(d1.type), 3), 30) << "the overview is not already there";
  // The key help sits at the top-left, below the title; h hides it, which changes that part.
  viz::InspectionViewer viewer;
  viewer.setInputRun(run);
  viewer.setWindowSize(800, 500);
  viewer.setScript({"h"}, dir / "nohelp.png");
  viewer.spin();
  const Png nohelp = readPng(dir / "nohelp.png");
  int changed = 0;
  for (int row = 70; row < 180; ++row)
    for (int col = 10; col < 170; ++col) {
      const auto a = start.at(col, row), b = nohelp.at(col, row);
      changed += std::abs(a[0] - b[0]) + std::abs(a[1] - b[1]) + std::abs(a[2] - b[2]) > 90 ? 1 : 0;
    }
  EXPECT_GT(changed, 150);
}

}  // namespace
}  // namespace dingdent::test
