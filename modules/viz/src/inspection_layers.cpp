#include <pcl/point_types.h>
#include <vtkActor.h>
#include <vtkFloatArray.h>
#include <vtkPointData.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkScalarBarActor.h>
#include <vtkSphereSource.h>
#include <vtkTextProperty.h>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <set>
#include <unordered_map>

#include "dingdent/common/format.h"
#include "dingdent/io/scan_reader.h"
#include "dingdent/viz/colors.h"
#include "dingdent/viz/display_level.h"
#include "dingdent/viz/height_profile.h"
#include "dingdent/viz/rejection_summary.h"
#include "inspection_scene_impl.h"
#include "scene_props.h"

namespace dingdent::viz {

using detail::LineSet;
using detail::rectangle2D;
using detail::sLookupTable;

void InspectionScene::Builder::setUp() {
  // Labels go on a layer above the scene, sharing its camera, so the surface never hides them.
  overlay_ = vtkSmartPointer<vtkRenderer>::New();
  overlay_->SetLayer(1);
  overlay_->SetActiveCamera(renderer_->GetActiveCamera());
  overlay_->InteractiveOff();
  viewer_.getRenderWindow()->SetNumberOfLayers(2);
  viewer_.getRenderWindow()->AddRenderer(overlay_);
  viewer_.setShowFPS(false);
  renderer_->GradientBackgroundOn();
  renderer_->SetBackground(0.80, 0.82, 0.86);
  renderer_->SetBackground2(0.99, 0.99, 1.0);
}

// The panel's frame: area-weighted outward normal, in-plane principal axes.
void InspectionScene::Builder::frame() {
  const RunFolder& run = run_;
  std::vector<Eigen::Vector3d> pts;
  if (run.mesh) {
    const auto& m = *run.mesh;
    Eigen::Vector3d n = Eigen::Vector3d::Zero();
    for (std::size_t t = 0; t < m.triangles.size(); ++t) n += m.faceNormalScaled(t).cast<double>();
    if (n.norm() > 1e-12) impl_.normal = n.normalized();
    const std::size_t step = std::max<std::size_t>(1, m.vertices.size() / 20000);
    for (std::size_t i = 0; i < m.vertices.size(); i += step) pts.push_back(m.vertices[i].cast<double>());
  } else {
    for (const auto& d : run.deformations) {
      pts.push_back(d.d.bbox_min);
      pts.push_back(d.d.bbox_max);
    }
  }
  if (!pts.empty()) {
    Eigen::Vector3d lo = pts[0], hi = pts[0];
    for (const auto& p : pts) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    impl_.center = 0.5 * (lo + hi);
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (const auto& p : pts) cov += (p - impl_.center) * (p - impl_.center).transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
    if (!run.mesh) impl_.normal = eig.eigenvectors().col(0);
    // Screen up: world +y (+z when the panel faces along y) laid into the panel's plane, so
    // a panel scanned in xy looks like a plot of it; a square panel is not turned by PCA's
    // arbitrary axes.
    const Eigen::Vector3d pref = std::abs(impl_.normal.y()) > 0.9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitY();
    Eigen::Vector3d a2 = pref - pref.dot(impl_.normal) * impl_.normal;
    if (a2.norm() < 1e-6) a2 = impl_.normal.unitOrthogonal();
    a2.normalize();
    const Eigen::Vector3d a1 = a2.cross(impl_.normal);
    impl_.major = a1;
    impl_.up = a2;
  }
  impl_.extent_points = pts;
  if (run.report.contains("viewpoint") && run.report["viewpoint"].is_array() && run.report["viewpoint"].size() == 3) {
    const auto& v = run.report["viewpoint"];
    if (v[0].is_number() && v[1].is_number() && v[2].is_number())
      impl_.viewpoint = Eigen::Vector3d(v[0].get<double>(), v[1].get<double>(), v[2].get<double>());
  }
  size_ref_ = 1.0;
  for (const auto& p : pts) size_ref_ = std::max(size_ref_, (p - impl_.center).norm());
}

// Surface coloured by s (deviation and segments ready as other arrays), with the rejected
// segments and the feature voxels over it. A mesh beyond the display budget is drawn through
// its display level of detail.
void InspectionScene::Builder::surface() {
  const RunFolder& run = run_;
  threshold_ = run.analysis ? run.analysis->threshold : 0.0;
  s_top_ = threshold_ > 0 ? 2.0 * threshold_ : 0.0;
  if (s_top_ <= 0)
    for (float s : run.vertex_s) s_top_ = std::max(s_top_, static_cast<double>(s));
  if (s_top_ <= 0) s_top_ = 1.0;
  impl_.s_top = s_top_;
  impl_.s_bar_title = std::string("s, level ") + (run.analysis ? std::to_string(run.analysis->level) : "?");
  impl_.deviation_range = scene_.deviation_range_ > 0 ? scene_.deviation_range_ : detail::autoDeviationRange(run);
  if (!run.mesh) return;
  const DisplayLevel level = makeDisplayLevel(*run.mesh, scene_.display_limit_);
  const auto& m = level.reduced ? level.mesh : *run.mesh;
  impl_.display_triangles = m.triangles.size();
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetNumberOfPoints(static_cast<vtkIdType>(m.vertices.size()));
  for (std::size_t i = 0; i < m.vertices.size(); ++i)
    points->SetPoint(static_cast<vtkIdType>(i), m.vertices[i].x(), m.vertices[i].y(), m.vertices[i].z());
  auto polys = vtkSmartPointer<vtkCellArray>::New();
  for (const auto& t : m.triangles) {
    const vtkIdType ids[3] = {t[0], t[1], t[2]};
    polys->InsertNextCell(3, ids);
  }
  auto poly = vtkSmartPointer<vtkPolyData>::New();
  poly->SetPoints(points);
  poly->SetPolys(polys);
  if (m.hasVertexNormals()) {
    auto normals = vtkSmartPointer<vtkFloatArray>::New();
    normals->SetNumberOfComponents(3);
    normals->SetNumberOfTuples(static_cast<vtkIdType>(m.vertices.size()));
    for (std::size_t i = 0; i < m.vertices.size(); ++i)
      normals->SetTuple3(static_cast<vtkIdType>(i), m.vertex_normals[i].x(), m.vertex_normals[i].y(), m.vertex_normals[i].z());
    poly->GetPointData()->SetNormals(normals);
  }
  detail::addColourArrays(poly, run, level.reduced ? &level.source_vertex : nullptr);
  auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
  mapper->SetInputData(poly);
  mapper->ScalarVisibilityOff();
  mapper->SetResolveCoincidentTopologyToPolygonOffset();
  mapper->SetRelativeCoincidentTopologyPolygonOffsetParameters(1.0, 1.0);
  impl_.surface = poly;
  impl_.surface_mapper = mapper;
  scene_.setColouring(Colouring::S);
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  actor->GetProperty()->SetColor(0.8, 0.8, 0.8);
  actor->GetProperty()->SetAmbient(0.25);
  actor->GetProperty()->SetDiffuse(0.8);
  actor->GetProperty()->SetSpecular(0.15);
  actor->GetProperty()->SetSpecularPower(20);
  add(Layer::Surface, actor);
  std::vector<float> segment_drawn;
  if (run.vertex_segment.size() == run.mesh->vertices.size()) {
    segment_drawn.resize(m.vertices.size());
    for (std::size_t i = 0; i < m.vertices.size(); ++i) segment_drawn[i] = run.vertex_segment[level.reduced ? level.source_vertex[i] : i];
  }
  rejectedSegments(m, segment_drawn, points, poly);
  featureVoxels();
}

// Rejected segments: their triangles a faint grey veil over the surface (its colour still
// shows through), no label: the legend counts them by reason.
void InspectionScene::Builder::rejectedSegments(const geometry::TriangleMesh& m, const std::vector<float>& segment,
                                                const vtkSmartPointer<vtkPoints>& points,
                                                const vtkSmartPointer<vtkPolyData>& poly) {
  const RunFolder& run = run_;
  if (segment.size() != m.vertices.size()) return;
    std::set<int> rejected;
    for (const auto& d : run.deformations)
      if (!d.kept && d.segment > 0) rejected.insert(d.segment);
    auto muted = vtkSmartPointer<vtkCellArray>::New();
    for (const auto& t : m.triangles) {
      const int s0 = static_cast<int>(std::lround(segment[static_cast<std::size_t>(t[0])]));
      if (!rejected.count(s0)) continue;
      bool same = true;
      for (int k = 1; k < 3; ++k) same = same && std::lround(segment[static_cast<std::size_t>(t[k])]) == s0;
      if (!same) continue;
      const vtkIdType ids[3] = {t[0], t[1], t[2]};
      muted->InsertNextCell(3, ids);
    }
    if (muted->GetNumberOfCells() > 0) {
      auto mpoly = vtkSmartPointer<vtkPolyData>::New();
      mpoly->SetPoints(points);
      mpoly->SetPolys(muted);
      if (poly->GetPointData()->GetNormals()) mpoly->GetPointData()->SetNormals(poly->GetPointData()->GetNormals());
      auto mm = vtkSmartPointer<vtkPolyDataMapper>::New();
      mm->SetInputData(mpoly);
      mm->ScalarVisibilityOff();
      mm->SetResolveCoincidentTopologyToPolygonOffset();
      mm->SetRelativeCoincidentTopologyPolygonOffsetParameters(-1.0, -1.0);
      auto ma = vtkSmartPointer<vtkActor>::New();
      ma->SetMapper(mm);
      const Rgb g = rejectedColor();
      ma->GetProperty()->SetColor(g[0], g[1], g[2]);
      ma->GetProperty()->SetAmbient(0.3);
      ma->GetProperty()->SetOpacity(0.45);
      add(Layer::Rejected, ma);
    }
}

// Feature voxels: level-L cells whose s reaches the threshold. A cell's s is the lowest
// vertex s over its triangles (vertex s is the highest s of the incident triangles, so
// this is the node's s wherever a vertex lies wholly inside one cell).
void InspectionScene::Builder::featureVoxels() {
  const RunFolder& run = run_;
  const auto& m = *run.mesh;
  const double threshold = threshold_;
  if (!(run.analysis && run.vertex_s.size() == m.vertices.size() && run.analysis->root_size_mm > 0 && threshold > 0)) return;
    const auto& a = *run.analysis;
    const double cell = a.root_size_mm / static_cast<double>(1ull << std::clamp(a.level, 0, 20));
    const long cells = 1l << std::clamp(a.level, 0, 20);
    std::unordered_map<std::uint64_t, float> cell_s;
    for (std::size_t t = 0; t < m.triangles.size(); ++t) {
      const Eigen::Vector3d c = m.centroid(t).cast<double>();
      std::uint64_t key = 0;
      for (int k = 0; k < 3; ++k) {
        const long i = std::clamp(static_cast<long>(std::floor((c[k] - a.root_origin[k]) / cell)), 0l, cells - 1);
        key = (key << 21) | static_cast<std::uint64_t>(i);
      }
      float lo = run.vertex_s[static_cast<std::size_t>(m.triangles[t][0])];
      for (int k = 1; k < 3; ++k) lo = std::min(lo, run.vertex_s[static_cast<std::size_t>(m.triangles[t][k])]);
      auto it = cell_s.find(key);
      if (it == cell_s.end()) cell_s.emplace(key, lo);
      else it->second = std::min(it->second, lo);
    }
    LineSet voxels;
    for (const auto& [key, s] : cell_s) {
      if (s < threshold) continue;
      const Eigen::Vector3d idx(static_cast<double>((key >> 42) & 0x1fffff), static_cast<double>((key >> 21) & 0x1fffff),
                                static_cast<double>(key & 0x1fffff));
      const Eigen::Vector3d lo = a.root_origin + idx * cell;
      voxels.addBox(lo, lo + Eigen::Vector3d::Constant(cell));
    }
    if (voxels.lines->GetNumberOfCells() > 0) add(Layer::FeatureVoxels, voxels.actor(featureVoxelColor(), 1.0, 0.3));
}

// Kept deformations: box, mark, height profile line; their numbered labels are laid out in 2D
// per image (overview_overlay.cpp). Rejected segments have no label and no box.
void InspectionScene::Builder::deformations() {
  const RunFolder& run = run_;
  const double font_scale_ = scene_.font_scale_;
  const double size_ref = size_ref_;
  impl_.profile_lines.assign(run.deformations.size(), nullptr);
  for (std::size_t i = 0; i < run.deformations.size(); ++i) {
    const auto& item = run.deformations[i];
    const auto& d = item.d;
    if (!item.kept) continue;
    const Rgb color = deformationColor(d.type);
    LineSet box;
    box.addBox(d.bbox_min, d.bbox_max);
    add(Layer::Deformations, box.actor(color, 2.0 * std::max(1.0, font_scale_)));
    auto sphere = vtkSmartPointer<vtkSphereSource>::New();
    sphere->SetCenter(d.centroid.x(), d.centroid.y(), d.centroid.z());
    sphere->SetRadius(std::clamp(0.12 * std::max(d.width_mm, 1.0), 0.4, 0.02 * size_ref + 0.4));
    sphere->SetThetaResolution(24);
    sphere->SetPhiResolution(16);
    auto sm = vtkSmartPointer<vtkPolyDataMapper>::New();
    sm->SetInputConnection(sphere->GetOutputPort());
    auto mark = vtkSmartPointer<vtkActor>::New();
    mark->SetMapper(sm);
    mark->GetProperty()->SetColor(color[0], color[1], color[2]);
    mark->GetProperty()->LightingOff();  // flat: the mark has exactly the deformation's colour
    add(Layer::Deformations, mark);
    if (!run.mesh) continue;
    HeightProfile profile;
    profile.setInputMesh(run.mesh);
    profile.setDeformation(d);
    HeightProfileResult r;
    profile.compute(r);
    std::vector<Eigen::Vector3d> line;
    const double lift = 0.02 * std::max(d.width_mm, 1.0);
    for (const auto& s : r.samples) line.push_back(r.origin + s.t * r.direction + (s.height + lift) * r.normal);
    LineSet ls;
    ls.addPolyline(line);
    if (ls.lines->GetNumberOfCells() > 0) {
      auto actor = ls.actor(profileLineColor(), 3.0 * std::max(1.0, font_scale_));
      impl_.profile_lines[i] = actor;
      add(Layer::ProfileLine, actor);
    }
  }
}

// The colour bar (of s, or of the deviation: setColouring swaps its table), bottom of the
// right-hand column.
void InspectionScene::Builder::colourBar() {
  const RunFolder& run = run_;
  const double font_scale_ = scene_.font_scale_;
  const int base_font = base_font_;
  if (!(run.mesh && !run.vertex_s.empty())) return;
  auto bar = vtkSmartPointer<vtkScalarBarActor>::New();
  bar->SetLookupTable(sLookupTable(s_top_));
  bar->SetTitle(impl_.s_bar_title.c_str());
  bar->SetNumberOfLabels(5);
  bar->SetLabelFormat("%.3f");
  bar->SetDrawAnnotations(false);
  bar->SetAnnotationTextScaling(false);
  bar->SetMaximumWidthInPixels(static_cast<int>(120 * font_scale_));
  bar->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
  bar->GetPositionCoordinate()->SetValue(kBarX, kBarY);
  bar->SetWidth(kBarW);
  bar->SetHeight(kBarH);
  bar->SetUnconstrainedFontSize(true);
  for (vtkTextProperty* p : {bar->GetTitleTextProperty(), bar->GetLabelTextProperty(), bar->GetAnnotationTextProperty()}) {
    p->SetColor(0.08, 0.08, 0.1);
    p->SetShadow(false);
    p->SetItalic(false);
    p->SetFontSize(base_font);
  }
  bar->GetTitleTextProperty()->SetBold(true);
  bar->DrawBackgroundOn();
  bar->GetBackgroundProperty()->SetColor(1.0, 1.0, 1.0);
  bar->GetBackgroundProperty()->SetOpacity(0.75);
  impl_.bar = bar;
  add(Layer::Legend, bar);
  scene_.setColouring(impl_.colouring);  // the bar follows the colouring already chosen
}

// The legend, top-right: the kept deformations by type, the rejected segments counted by
// reason (at most kLegendReasons lines however many there are), the other marks.
void InspectionScene::Builder::legend() {
  const RunFolder& run = run_;
  struct Entry {
    std::string text;
    Rgb color;
  };
  std::vector<Entry> entries;
  std::size_t dings = 0, dents = 0;
  std::vector<std::string> reasons;
  for (const auto& d : run.deformations) {
    if (!d.kept) reasons.push_back(d.d.reason);
    else (d.d.type == report::DeformationType::Ding ? dings : dents) += 1;
  }
  auto plural = [](std::size_t n, const char* one) { return std::to_string(n) + " " + one + (n == 1 ? "" : "s"); };
  if (dings) entries.push_back({plural(dings, "ding") + " (numbered)", deformationColor(report::DeformationType::Ding)});
  if (dents) entries.push_back({plural(dents, "dent") + " (numbered)", deformationColor(report::DeformationType::Dent)});
  if (!reasons.empty()) {
    entries.push_back({plural(reasons.size(), "segment") + " rejected (grey):", rejectedColor()});
    for (const auto& r : summariseRejections(reasons, kLegendReasons)) entries.push_back({"  " + r.text(), {-1, -1, -1}});
  }
  if (scene_.hasLayer(Layer::FeatureVoxels)) entries.push_back({"feature voxel: s >= threshold", featureVoxelColor()});
  if (entries.empty()) return;
  const int font = static_cast<int>(std::lround(base_font_ * 0.85));
  const int line = static_cast<int>(std::lround(font * 1.4)), pad = static_cast<int>(std::lround(font * 0.5));
  double text_w = 0;
  std::vector<vtkSmartPointer<vtkTextActor>> texts;
  for (const auto& e : entries) {
    auto text = vtkSmartPointer<vtkTextActor>::New();
    text->SetInput(e.text.c_str());
    text->GetTextProperty()->SetFontSize(font);
    text->GetTextProperty()->SetColor(0.08, 0.08, 0.1);
    text->GetTextProperty()->SetVerticalJustificationToBottom();
    text_w = std::max(text_w, detail::textSize(text->GetTextProperty(), e.text).x());
    texts.push_back(text);
  }
  impl_.legend_w = text_w + 1.6 * font + 2 * pad;
  impl_.legend_h = line * static_cast<double>(entries.size()) + 2 * pad - (line - font);
  auto piece = [&](vtkSmartPointer<vtkProp> prop, double x, double y, bool text) {
    impl_.legend_pieces.push_back({prop, x, y, text});
    impl_.legend_box.push_back(prop);
    add(Layer::Legend, prop);
  };
  piece(rectangle2D(0, 0, static_cast<int>(impl_.legend_w), static_cast<int>(impl_.legend_h), {1.0, 1.0, 1.0}, 0.85), 0, 0, false);
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const int y = pad + line * static_cast<int>(entries.size() - 1 - i);
    if (entries[i].color[0] >= 0) piece(rectangle2D(pad, y, font, font, entries[i].color, 1.0), 0, 0, false);
    piece(texts[i], pad + 1.6 * font, y, true);
  }
}

// Title: what was scanned, what was found and in which size range, how it was decided.
void InspectionScene::Builder::title() {
  const RunFolder& run = run_;
  const int base_font = base_font_;
  const double threshold = threshold_;
  std::size_t dings = 0, dents = 0;
  for (const auto& d : run.deformations)
    if (d.kept) (d.d.type == report::DeformationType::Ding ? dings : dents) += 1;
  const std::size_t rejected = run.deformations.size() - run.keptCount();
  auto count = [](std::size_t n, const char* what) { return std::to_string(n) + " " + what + (n == 1 ? "" : "s"); };
  std::string found = dings && dents ? count(dings, "ding") + " and " + count(dents, "dent")
                      : dings        ? count(dings, "ding")
                      : dents        ? count(dents, "dent")
                                     : std::string("no ding or dent");
  found += " found";
  if (run.report.contains("operator")) {
    const auto& op = run.report["operator"];
    found += " (" + fixed(op.value("min_size_mm", 0.0), 0) + "-" + fixed(op.value("max_size_mm", 0.0), 0) + " mm across)";
  }
  std::string line1 = run.inputName() + ":  " + found + ",  " + std::to_string(rejected) + " segment" +
                      (rejected == 1 ? "" : "s") + " rejected";
  std::string line2;
  if (run.analysis)
    line2 = "octree level " + std::to_string(run.analysis->level) + " (cell " + fixed(run.analysis->cell_size_mm, 2) +
            " mm), feature where " + run.analysis->metric + " >= " + fixed(threshold, 4) +
            (run.analysis->threshold_method.empty() ? "" : " (" + run.analysis->threshold_method + ")");
  auto title = vtkSmartPointer<vtkTextActor>::New();
  title->SetInput((line1 + (line2.empty() ? "" : "\n" + line2)).c_str());
  title->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
  title->GetPositionCoordinate()->SetValue(0.008, 0.99);
  auto* p = title->GetTextProperty();
  p->SetFontSize(static_cast<int>(std::lround(base_font * 1.1)));
  p->SetColor(0.05, 0.05, 0.08);
  p->SetVerticalJustificationToTop();
  p->SetLineSpacing(1.15);
  p->SetBackgroundColor(1.0, 1.0, 1.0);
  p->SetBackgroundOpacity(0.75);
  impl_.title = title;
  impl_.overview_title = line1 + (line2.empty() ? "" : "\n" + line2);
  impl_.title_size = detail::textSize(p, impl_.overview_title);
  addLabel(Layer::Title, title);  // above the 3D labels
}

// The raw input cloud, hidden until asked for.
void InspectionScene::Builder::rawCloud() {
  const RunFolder& run = run_;
  if (!scene_.load_raw_) return;
  const auto path = run.inputScan();
  if (path.empty()) {
    scene_.raw_problem_ = "the input scan " + run.report.value("input", std::string("?")) + " is not found from here";
  } else {
    try {
      io::Scan scan = io::readScan(path.string());
      pcl::visualization::PointCloudColorHandlerCustom<pcl::PointNormal> grey(scan.cloud, 60, 64, 72);
      viewer_.addPointCloud<pcl::PointNormal>(scan.cloud, grey, "dingdent_raw");
      viewer_.setPointCloudRenderingProperties(pcl::visualization::PCL_VISUALIZER_POINT_SIZE, 2, "dingdent_raw");
      auto& clouds = *viewer_.getCloudActorMap();
      impl_.props[Layer::RawCloud].push_back(clouds["dingdent_raw"].actor);
    } catch (const std::exception& e) {
      scene_.raw_problem_ = e.what();
    }
  }
}

void InspectionScene::addTo(pcl::visualization::PCLVisualizer& viewer) {
  Builder build(*this, viewer);
  build.setUp();
  build.frame();
  build.surface();
  build.deformations();
  build.colourBar();
  build.legend();
  build.markerLabels();
  build.scaleAndUp();
  build.title();
  build.rawCloud();
  for (auto& [layer, list] : impl_->props) impl_->shown[layer] = true;
  setVisible(Layer::RawCloud, false);
  setVisible(Layer::ProfileLine, false);
}

}  // namespace dingdent::viz
