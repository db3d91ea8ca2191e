// The overview picture, the deviation map, the viewer's keys and its level of detail: what can
// be checked without a person (pixels of snapshots under Xvfb, label boxes, the key table).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>

#include "dented_grid.h"
#include "dingdent/io/scan_writer.h"
#include "dingdent/viz/colors.h"
#include "dingdent/viz/display_level.h"
#include "dingdent/viz/inspection_viewer.h"
#include "dingdent/viz/label_layout.h"
#include "dingdent/viz/point_probe.h"
#include "dingdent/viz/rejection_summary.h"
#include "dingdent/viz/snapshot.h"
#include "dingdent/viz/viewer_keys.h"
#include "viz_test_support.h"

namespace dingdent::test {
namespace {
namespace fs = std::filesystem;

// scripts/surface-fraction's rule: a pixel shows the coloured surface when it is saturated.
double surfaceFraction(const Png& png) {
  std::size_t hits = 0;
  for (int row = 0; row < png.height; ++row)
    for (int col = 0; col < png.width; ++col) {
      const auto c = png.at(col, row);
      const int hi = std::max({c[0], c[1], c[2]}), lo = std::min({c[0], c[1], c[2]});
      hits += hi >= 40 && hi - lo >= 0.25 * hi ? 1 : 0;
    }
  return static_cast<double>(hits) / (static_cast<double>(png.width) * png.height);
}

void expectNoOverlaps(const std::vector<viz::PixelBox>& labels, const std::vector<viz::PixelBox>& reserved, double w, double h) {
  for (std::size_t i = 0; i < labels.size(); ++i) {
    EXPECT_GE(labels[i].x0, 0.0);
    EXPECT_GE(labels[i].y0, 0.0);
    EXPECT_LE(labels[i].x1, w);
    EXPECT_LE(labels[i].y1, h);
    for (std::size_t j = 0; j < i; ++j) EXPECT_FALSE(labels[i].overlaps(labels[j])) << "labels " << i << " and " << j;
    for (std::size_t j = 0; j < reserved.size(); ++j) EXPECT_FALSE(labels[i].overlaps(reserved[j])) << "label " << i << ", reserved " << j;
  }
}

TEST(RejectionSummary, NamesTheKindOfEachReasonTheBoundsWrite) {
  EXPECT_EQ(viz::rejectionKind("0.031 mm deep, within the noise (0.040 mm) of the surface around it"), "below the noise");
  EXPECT_EQ(viz::rejectionKind("nothing stands out of the noise: highest 0.020 mm, band 0.030 mm"), "below the noise");
  EXPECT_EQ(viz::rejectionKind("on the scan's border: surface around it in only 40% of the directions (needs 70%)"),
            "on the scan's border");
  EXPECT_EQ(viz::rejectionKind("4.43 mm wide, below the smallest diameter 5.60 mm"), "smaller than the size range");
  EXPECT_EQ(viz::rejectionKind("probability 0.00 that it is real, below 0.50 (weakest evidence: surround_coverage -2.10)"),
            "on the scan's border");
  EXPECT_EQ(viz::rejectionKind("probability 0.10 that it is real, below 0.50 (weakest evidence: depth_to_noise 0.30)"),
            "below the noise");
  EXPECT_EQ(viz::rejectionKind("probability 0.47 that it is real, below 0.50 (weakest evidence: area_to_min_disc 1.72)"),
            "a few samples, not a bowl");
  EXPECT_EQ(viz::rejectionKind("the same deformation as #3"), "duplicates of a kept one");
  EXPECT_EQ(viz::rejectionKind("something new: 3 mm"), "something new");
}

TEST(RejectionSummary, ManyReasonsFitInAFewLinesLargestFirstCountsKept) {
  std::vector<std::string> reasons;
  for (int i = 0; i < 62; ++i) reasons.push_back("nothing stands out of the noise: highest 0.0" + std::to_string(i % 9) + " mm, band 0.03 mm");
  for (int i = 0; i < 11; ++i) reasons.push_back("on the scan's border: surface around it in only 3" + std::to_string(i % 9) + "% of the directions");
  for (int i = 0; i < 30; ++i) reasons.push_back("unheard-of reason " + std::string(1, static_cast<char>('a' + i % 15)));
  const auto lines = viz::summariseRejections(reasons, 7);
  ASSERT_EQ(lines.size(), 7u);
  EXPECT_EQ(lines[0].text(), "62 below the noise");
  EXPECT_EQ(lines[1].text(), "11 on the scan's border");
  EXPECT_EQ(lines.back().kind, "other reasons");
  std::size_t total = 0;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    total += lines[i].count;
    if (i > 0 && i + 1 < lines.size()) {
      EXPECT_GE(lines[i - 1].count, lines[i].count);
    }
  }
  EXPECT_EQ(total, reasons.size());
}

TEST(LabelLayout, CrowdedMarksGetLabelsThatNeverOverlapEachOtherOrTheReservedParts) {
  std::mt19937 rng(7);
  std::normal_distribution<double> near(0.0, 25.0);
  std::vector<viz::LabelRequest> labels;
  for (int i = 0; i < 40; ++i) labels.push_back({{500 + near(rng), 300 + near(rng)}, 60, 18});
  const std::vector<viz::PixelBox> reserved = {{0, 0, 500, 40}, {800, 0, 1000, 200}};
  const auto boxes = viz::placeLabels(labels, 1000, 600, reserved);
  ASSERT_EQ(boxes.size(), labels.size());
  expectNoOverlaps(boxes, reserved, 1000, 600);
  // A lone mark's label sits right beside it.
  const auto lone = viz::placeLabels({{{300, 300}, 60, 18}}, 1000, 600, {});
  EXPECT_LT((lone[0].nearest({300, 300}) - Eigen::Vector2d(300, 300)).norm(), 20.0);
}

TEST(ViewerKeys, EveryActionHasOneKeyNoneIsPclsAndTheHelpListsThemAll) {
  std::set<std::string> keys;
  std::set<int> actions;
  for (const auto& k : viz::viewerKeys()) {
    EXPECT_TRUE(keys.insert(k.key).second) << "key " << k.key << " twice";
    EXPECT_TRUE(actions.insert(static_cast<int>(k.action)).second) << "action of " << k.key << " twice";
    EXPECT_EQ(viz::viewerAction(k.key), k.action);
    EXPECT_NE(viz::viewerHelp().find(k.key + "   " + k.help), std::string::npos) << k.key;
  }
  // PCL's interactor keys that would fight ours (representation, screenshot, camera, quit).
  for (const char* pcl_key : {"p", "w", "s", "j", "c", "f", "r", "e", "q", "o", "u", "g"})
    EXPECT_EQ(viz::viewerAction(pcl_key), viz::ViewerAction::None) << pcl_key;
  EXPECT_EQ(viz::viewerAction("n"), viz::ViewerAction::NextDeformation);
  EXPECT_EQ(viz::viewerAction("2"), viz::ViewerAction::ColourDeviation);
  EXPECT_EQ(viz::viewerAction("F13"), viz::ViewerAction::None);
}

TEST(DisplayLevel, ABigMeshIsClusteredToTheBudgetWithEachVertexOnItsSource) {
  const geometry::TriangleMesh mesh = makeDeformedGrid(301, 0.5f, {{75, 75, 30, -1.0f}});
  ASSERT_GT(mesh.triangles.size(), 170000u);
  EXPECT_FALSE(viz::makeDisplayLevel(mesh, mesh.triangles.size()).reduced);
  const auto level = viz::makeDisplayLevel(mesh, 20000);
  ASSERT_TRUE(level.reduced);
  EXPECT_LE(level.mesh.triangles.size(), 22000u);
  EXPECT_GT(level.mesh.triangles.size(), 5000u);
  ASSERT_EQ(level.source_vertex.size(), level.mesh.vertices.size());
  for (std::size_t i = 0; i < level.mesh.vertices.size(); ++i) {
    ASSERT_LT(level.source_vertex[i], mesh.vertices.size());
    EXPECT_LT((level.mesh.vertices[i] - mesh.vertices[level.source_vertex[i]]).norm(), 1e-4f);
  }
  // It still covers the panel: its box is the full mesh's, within a cell or two.
  Eigen::Vector3f lo = level.mesh.vertices[0], hi = lo;
  for (const auto& v : level.mesh.vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  EXPECT_LT(lo.x(), 3.0f);
  EXPECT_GT(hi.x(), 147.0f);
}

TEST(PointProbe, NamesTheVertexsSAndDeviationAndItsDeformation) {
  auto run = knownRun();
  const int dent = [&] {
    for (const auto& d : run->deformations)
      if (d.kept && d.d.type == report::DeformationType::Dent) return d.d.id;
    return 0;
  }();
  const auto& d = run->deformations[static_cast<std::size_t>(run->findKept(dent))];
  const std::string text = viz::probePoint(*run, d.d.centroid.cast<float>());
  EXPECT_NE(text.find(" s 0."), std::string::npos) << text;
  EXPECT_NE(text.find("deviation -"), std::string::npos) << text;
  if (d.segment > 0) {
    EXPECT_NE(text.find("= #" + std::to_string(dent) + " dent"), std::string::npos) << text;
  }
}

// A point of deformation d, a quarter of its width off its centre along the panel (clear of
// its mark and box), in the image.
Eigen::Vector2d besideCentre(const viz::SnapshotRenderer& r, const report::Deformation& d) {
  return viz::InspectionScene::project(r.camera(), r.width(), r.height(), d.centroid + Eigen::Vector3d(0.25 * d.width_mm, 0, 0));
}

TEST(Overview, FillsTheImageWithTheSurfaceAndItsLabelsNeverOverlap) {
  DINGDENT_REQUIRE_DISPLAY();
  auto run = knownRun();
  viz::SnapshotRenderer renderer;
  renderer.setInputRun(run);
  renderer.setSize(1200, 750);
  const Png png = decodePng(renderer.renderPng());
  EXPECT_GE(surfaceFraction(png), 0.40);
  ASSERT_TRUE(renderer.scene());
  EXPECT_EQ(renderer.scene()->labelBoxes().size(), run->keptCount());
  expectNoOverlaps(renderer.scene()->labelBoxes(), renderer.scene()->reservedBoxes(), 1200, 750);
  // The camera looks straight at the panel (a flat grid facing +z): along its normal.
  const Eigen::Vector3d view = (renderer.camera().focal - renderer.camera().position).normalized();
  EXPECT_LT(view.dot(Eigen::Vector3d::UnitZ()), -0.999);
}

// A crop cut at 45 degrees to the world axes (a diamond when upright) and a long thin strip:
// the fitted camera keeps every vertex in the image, clear of the legend column, and fills
// the usable part in one direction at least.
TEST(Overview, TheCameraIsFittedToThePanelWhateverItsShape) {
  const geometry::TriangleMesh grid = makeGridMesh(81, 1.0f);
  for (const auto& [name, transform] : std::vector<std::pair<std::string, Eigen::Matrix3f>>{
           {"diamond", Eigen::AngleAxisf(0.785398f, Eigen::Vector3f::UnitZ()).toRotationMatrix()},
           {"strip", Eigen::Vector3f(4.0f, 0.5f, 1.0f).asDiagonal().toDenseMatrix()}}) {
    SCOPED_TRACE(name);
    TempDir dir;
    geometry::TriangleMesh mesh = grid;
    io::MeshExtras extras;
    extras.scalars.push_back({"s", {}});
    for (auto& v : mesh.vertices) {
      extras.scalars[0].values.push_back(0.2f + 0.01f * v.x());  // a ramp: coloured, saturated
      v = transform * v;
    }
    io::writeMesh((dir / "mesh.ply").string(), mesh, extras);
    writeTextFile(dir / "report.json", R"({"deformations": [], "viewpoint": [0, 0, 800]})");
    auto run = std::make_shared<viz::RunFolder>(viz::loadRunFolder(dir.path()));
    DINGDENT_REQUIRE_DISPLAY();
    viz::SnapshotRenderer renderer;
    renderer.setInputRun(run);
    renderer.setSize(1200, 750);
    renderer.renderPng();
    double c0 = 1e9, c1 = -1e9, r0 = 1e9, r1 = -1e9;
    for (const auto& v : mesh.vertices) {
      bool in_front = false;
      const Eigen::Vector2d p = viz::InspectionScene::project(renderer.camera(), 1200, 750, v.cast<double>(), &in_front);
      ASSERT_TRUE(in_front);
      c0 = std::min(c0, p.x()), c1 = std::max(c1, p.x()), r0 = std::min(r0, p.y()), r1 = std::max(r1, p.y());
    }
    EXPECT_GE(c0, 0.0);
    EXPECT_LE(c1, 0.80 * 1200);  // left of the legend column
    EXPECT_GE(r0, 0.0);
    EXPECT_LE(r1, 750.0);
    EXPECT_TRUE(c1 - c0 > 0.85 * 0.78 * 1200 || r1 - r0 > 0.85 * 0.9 * 750) << (c1 - c0) << " x " << (r1 - r0);
    // The diamond is turned upright into a square: it covers the image's share a square can.
    // (An 8:1 strip cannot cover 40% of a 1.6:1 image; filling its length is all there is.)
    if (name == "diamond") {
      EXPECT_GE(surfaceFraction(decodePng(renderer.renderPng())), 0.40);
    }
  }
}

TEST(Overview, ManyRejectedSegmentsAreCountedInAShortLegendAndCrowdedLabelsStayApart) {
  DINGDENT_REQUIRE_DISPLAY();
  // The known panel's mesh with a report of 25 kept deformations crowded together and 110
  // rejected segments: what a real body panel's run looks like to the overview.
  TempDir dir;
  fs::copy_file(knownRunDir() / "mesh.ply", dir / "mesh.ply");
  nlohmann::json report = nlohmann::json::parse(readTextFile(knownRunDir() / "report.json"));
  report["deformations"] = nlohmann::json::array();
  report["rejected"] = nlohmann::json::array();
  for (int i = 0; i < 25; ++i) {
    const double x = 50 + 2.0 * (i % 5), y = 50 + 2.0 * (i / 5);
    report["deformations"].push_back({{"id", i + 1}, {"type", i % 2 ? "ding" : "dent"}, {"centroid", {x, y, 0.0}},
                                      {"normal", {0, 0, 1}}, {"width_mm", 3.0}, {"depth_mm", 0.5},
                                      {"bbox", {{"min", {x - 1, y - 1, -0.5}}, {"max", {x + 1, y + 1, 0.0}}}}});
  }
  const char* reasons[] = {"nothing stands out of the noise: highest 0.020 mm, band 0.030 mm",
                           "on the scan's border: surface around it in only 40% of the directions (needs 70%)",
                           "4.43 mm wide, below the smallest diameter 5.60 mm", "the same deformation as #2"};
  for (int i = 0; i < 110; ++i) {
    const double x = 10 + (i * 37) % 100, y = 10 + (i * 53) % 100;
    report["rejected"].push_back({{"id", 100 + i}, {"type", "dent"}, {"centroid", {x, y, 0.0}}, {"reason", reasons[i % 4]},
                                  {"bbox", {{"min", {x - 1, y - 1, -0.1}}, {"max", {x + 1, y + 1, 0.0}}}}});
  }
  writeTextFile(dir / "report.json", report.dump());
  auto run = std::make_shared<viz::RunFolder>(viz::loadRunFolder(dir.path()));
  viz::SnapshotRenderer renderer;
  renderer.setInputRun(run);
  renderer.setSize(1200, 750);
  const Png png = decodePng(renderer.renderPng());
  EXPECT_GE(surfaceFraction(png), 0.40);
  const auto* scene = renderer.scene();
  ASSERT_EQ(scene->labelBoxes().size(), 25u);
  expectNoOverlaps(scene->labelBoxes(), scene->reservedBoxes(), 1200, 750);
  // The legend: the four kinds of reason, a few lines, not 110.
  const auto reserved = scene->reservedBoxes();
  ASSERT_GE(reserved.size(), 2u);
  const viz::PixelBox& legend = reserved[1];
  EXPECT_LT(legend.y1 - legend.y0, 0.35 * 750) << "legend " << legend.y0 << ".." << legend.y1;
  EXPECT_GT(legend.y1 - legend.y0, 0.0);
}

TEST(Overview, DeviationMapIsBlueInTheDentRedOnTheDingWhiteAroundAndSegmentsTakeTheirTypesColour) {
  DINGDENT_REQUIRE_DISPLAY();
  auto run = knownRun();
  ASSERT_FALSE(run->vertex_deviation.empty());
  viz::SnapshotRenderer renderer;
  renderer.setInputRun(run);
  renderer.setSize(1200, 750);
  const Png s = decodePng(renderer.renderPng());
  renderer.setColouring(viz::Colouring::Deviation);
  const Png dev = decodePng(renderer.renderPng());
  EXPECT_GT(renderer.scene()->deviationRange(), 1.0);  // the deepest kept deformation: 1.5 mm
  renderer.setColouring(viz::Colouring::Segments);
  const Png seg = decodePng(renderer.renderPng());
  for (const auto& item : run->deformations) {
    if (!item.kept) continue;
    const Eigen::Vector2d at = besideCentre(renderer, item.d);
    const auto c = dev.at(static_cast<int>(at.x()), static_cast<int>(at.y()));
    if (item.d.type == report::DeformationType::Dent) EXPECT_GT(c[2], c[0] + 40) << "dent " << item.d.id << ": " << c[0] << "," << c[1] << "," << c[2];
    else EXPECT_GT(c[0], c[2] + 40) << "ding " << item.d.id << ": " << c[0] << "," << c[1] << "," << c[2];
    if (item.segment > 0) {
      const auto want = viz::toBytes(viz::deformationColor(item.d.type));
      EXPECT_GE(seg.countNear({want[0], want[1], want[2]}, 70, static_cast<int>(at.x()) - 2, static_cast<int>(at.y()) - 2,
                              static_cast<int>(at.x()) + 2, static_cast<int>(at.y()) + 2), 10) << "segment of " << item.d.id;
    }
  }
  // Far from both, the flat panel is on its reference: near white (shaded), not coloured.
  const Eigen::Vector2d flat = viz::InspectionScene::project(renderer.camera(), 1200, 750, Eigen::Vector3d(100, 20, 0));
  const auto w = dev.at(static_cast<int>(flat.x()), static_cast<int>(flat.y()));
  EXPECT_LT(std::max({w[0], w[1], w[2]}) - std::min({w[0], w[1], w[2]}), 40) << w[0] << "," << w[1] << "," << w[2];
  EXPECT_GT(std::min({w[0], w[1], w[2]}), 150);
  EXPECT_GT(surfaceFraction(s), 0.40);
}

TEST(Overview, ADisplayLevelOfDetailStillShowsTheDeformations) {
  DINGDENT_REQUIRE_DISPLAY();
  auto run = knownRun();
  viz::SnapshotRenderer renderer;
  renderer.setInputRun(run);
  renderer.setSize(960, 600);
  renderer.setDisplayTriangleLimit(8000);
  renderer.setColouring(viz::Colouring::Deviation);
  const Png png = decodePng(renderer.renderPng());
  EXPECT_LE(renderer.scene()->displayTriangles(), 9000u);
  EXPECT_LT(renderer.scene()->displayTriangles(), run->mesh->triangles.size());
  for (const auto& item : run->deformations) {
    if (!item.kept || item.d.type != report::DeformationType::Dent) continue;
    const Eigen::Vector2d at = besideCentre(renderer, item.d);
    const auto c = png.at(static_cast<int>(at.x()), static_cast<int>(at.y()));
    EXPECT_GT(c[2], c[0] + 40) << c[0] << "," << c[1] << "," << c[2];
  }
}

TEST(Viewer, KeysSwitchTheColouringAndTakeASnapshotInjectedIntoTheInteractor) {
  DINGDENT_REQUIRE_DISPLAY();
  auto run = knownRun();
  TempDir dir;
  auto shot = [&](std::vector<std::string> keys, const std::string& name) {
    viz::InspectionViewer viewer;
    viewer.setInputRun(run);
    viewer.setWindowSize(800, 500);
    viewer.setScript(std::move(keys), dir / name);
    viewer.spin();
    return readPng(dir / name);
  };
  const Png s = shot({}, "s.png"), dev = shot({"2"}, "deviation.png"), back = shot({"2", "1"}, "back.png");
  viz::SnapshotRenderer place;  // the same overview camera, for where the deformations land
  place.setInputRun(run);
  place.setSize(800, 500);
  place.renderPng();
  int changed = 0, restored = 0;
  for (int row = 0; row < 500; row += 4)
    for (int col = 0; col < 800; col += 4) {
      const auto a = s.at(col, row), b = dev.at(col, row), c = back.at(col, row);
      changed += std::abs(a[0] - b[0]) + std::abs(a[1] - b[1]) + std::abs(a[2] - b[2]) > 60 ? 1 : 0;
      restored += std::abs(a[0] - c[0]) + std::abs(a[1] - c[1]) + std::abs(a[2] - c[2]) > 60 ? 1 : 0;
    }
  EXPECT_GT(changed, 2000) << "2 recolours the panel";
  EXPECT_LT(restored, changed / 20) << "1 brings s back";
  for (const auto& item : run->deformations) {
    if (!item.kept || item.d.type != report::DeformationType::Dent) continue;
    const Eigen::Vector2d at = besideCentre(place, item.d);
    const auto c = dev.at(static_cast<int>(at.x()), static_cast<int>(at.y()));
    EXPECT_GT(c[2], c[0] + 40) << c[0] << "," << c[1] << "," << c[2];
  }
  // t writes the window into the run folder, as view-N.png.
  const fs::path written = knownRunDir() / "view-1.png";
  fs::remove(written);
  shot({"t"}, "t.png");
  ASSERT_TRUE(fs::exists(written));
  EXPECT_EQ(readPng(written).width, 800);
  fs::remove(written);
}

}  // namespace
}  // namespace dingdent::test
