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
#include "dingdent/viz/height_profile.h"
#include "inspection_scene_impl.h"
#include "scene_props.h"

namespace dingdent::viz {

using detail::LineSet;
using detail::label;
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
  size_ref_ = 1.0;
  for (const auto& p : pts) size_ref_ = std::max(size_ref_, (p - impl_.center).norm());
}

// Surface coloured by s, with the rejected segments and the feature voxels over it.
void InspectionScene::Builder::surface() {
  const RunFolder& run = run_;
  threshold_ = run.analysis ? run.analysis->threshold : 0.0;
  s_top_ = threshold_ > 0 ? 2.0 * threshold_ : 0.0;
  if (s_top_ <= 0)
    for (float s : run.vertex_s) s_top_ = std::max(s_top_, static_cast<double>(s));
  if (s_top_ <= 0) s_top_ = 1.0;
  auto lut = sLookupTable(s_top_);
  if (!run.mesh) return;
  const auto& m = *run.mesh;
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
  auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
  mapper->SetInputData(poly);
  if (run.vertex_s.size() == m.vertices.size()) {
    auto s = vtkSmartPointer<vtkFloatArray>::New();
    s->SetName("s");
    s->SetNumberOfTuples(static_cast<vtkIdType>(m.vertices.size()));
    for (std::size_t i = 0; i < m.vertices.size(); ++i) s->SetValue(static_cast<vtkIdType>(i), run.vertex_s[i]);
    poly->GetPointData()->SetScalars(s);
    mapper->SetLookupTable(lut);
    mapper->SetScalarRange(0.0, s_top_);
    mapper->SetScalarModeToUsePointData();
    mapper->InterpolateScalarsBeforeMappingOn();
    mapper->ScalarVisibilityOn();
  } else {
    mapper->ScalarVisibilityOff();
  }
  mapper->SetResolveCoincidentTopologyToPolygonOffset();
  mapper->SetRelativeCoincidentTopologyPolygonOffsetParameters(1.0, 1.0);
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  actor->GetProperty()->SetColor(0.8, 0.8, 0.8);
  actor->GetProperty()->SetAmbient(0.25);
  actor->GetProperty()->SetDiffuse(0.8);
  actor->GetProperty()->SetSpecular(0.15);
  actor->GetProperty()->SetSpecularPower(20);
  add(Layer::Surface, actor);
  rejectedSegments(points, poly);
  featureVoxels();
}

// Rejected segments: their triangles muted grey over the surface.
void InspectionScene::Builder::rejectedSegments(const vtkSmartPointer<vtkPoints>& points,
                                                const vtkSmartPointer<vtkPolyData>& poly) {
  const RunFolder& run = run_;
  const auto& m = *run.mesh;
  if (run.vertex_segment.size() != m.vertices.size()) return;
    std::set<int> rejected;
    for (const auto& d : run.deformations)
      if (!d.kept && d.segment > 0) rejected.insert(d.segment);
    auto muted = vtkSmartPointer<vtkCellArray>::New();
    for (const auto& t : m.triangles) {
      const int s0 = static_cast<int>(std::lround(run.vertex_segment[static_cast<std::size_t>(t[0])]));
      if (!rejected.count(s0)) continue;
      bool same = true;
      for (int k = 1; k < 3; ++k) same = same && std::lround(run.vertex_segment[static_cast<std::size_t>(t[k])]) == s0;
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

// Deformations and rejected segments: boxes, marks, labels, height profile lines.
void InspectionScene::Builder::deformations() {
  const RunFolder& run = run_;
  const double font_scale_ = scene_.font_scale_;
  const int base_font = base_font_;
  const double size_ref = size_ref_;
  const Eigen::Vector3d up = impl_.up;
  impl_.profile_lines.assign(run.deformations.size(), nullptr);
  LineSet rejected_boxes;
  const bool few_rejected = run.deformations.size() - run.keptCount() <= 5;
  for (std::size_t i = 0; i < run.deformations.size(); ++i) {
    const auto& item = run.deformations[i];
    const auto& d = item.d;
    const Eigen::Vector3d box_center = 0.5 * (d.bbox_min + d.bbox_max);
    const Eigen::Vector3d half = 0.5 * (d.bbox_max - d.bbox_min);
    const double up_extent = std::abs(half.x() * up.x()) + std::abs(half.y() * up.y()) + std::abs(half.z() * up.z());
    const Eigen::Vector3d anchor = box_center + up * up_extent;
    if (item.kept) {
      const Rgb color = deformationColor(d.type);
      LineSet box;
      box.addBox(d.bbox_min, d.bbox_max);
      add(Layer::Deformations, box.actor(color, 3.0 * std::max(1.0, font_scale_)));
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
      const std::string text = "#" + std::to_string(d.id) + " " + report::toString(d.type) + "  certainty " + fixed(d.certainty, 3);
      addLabel(Layer::Deformations, label(text, anchor, {0.05, 0.05, 0.08}, color, 0.9, base_font, true));
      if (run.mesh) {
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
    } else {
      rejected_boxes.addBox(d.bbox_min, d.bbox_max);
      // Few rejected segments: the reason on the label; many: a tag, the reasons in the legend.
      const std::string text = "R" + std::to_string(d.id) + (few_rejected ? ": " + d.reason : "");
      addLabel(Layer::Rejected, label(text, anchor, {0.25, 0.25, 0.28}, {0.93, 0.93, 0.94}, 0.8,
                                      static_cast<int>(std::lround(base_font * 0.8)), false));
    }
  }
  if (rejected_boxes.lines->GetNumberOfCells() > 0)
    add(Layer::Rejected, rejected_boxes.actor(rejectedColor(), 1.5 * std::max(1.0, font_scale_)));
}

// The colour bar of s.
void InspectionScene::Builder::colourBar() {
  const RunFolder& run = run_;
  const double font_scale_ = scene_.font_scale_;
  const int base_font = base_font_;
  if (!(run.mesh && !run.vertex_s.empty())) return;
  auto bar = vtkSmartPointer<vtkScalarBarActor>::New();
  auto bar_lut = sLookupTable(s_top_);
  bar->SetLookupTable(bar_lut);
  const std::string bar_title = std::string("s, level ") + (run.analysis ? std::to_string(run.analysis->level) : "?");
  bar->SetTitle(bar_title.c_str());
  bar->SetNumberOfLabels(5);
  bar->SetLabelFormat("%.3f");
  bar->SetDrawAnnotations(false);
  bar->SetAnnotationTextScaling(false);
  bar->SetMaximumWidthInPixels(static_cast<int>(120 * font_scale_));
  bar->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
  bar->GetPositionCoordinate()->SetValue(0.875, 0.12);
  bar->SetWidth(0.11);
  bar->SetHeight(0.62);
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
  add(Layer::Legend, bar);
}

// The legend: a white panel, a square and a line per entry.
void InspectionScene::Builder::legend() {
  const RunFolder& run = run_;
  const int base_font = base_font_;
  struct Entry {
    std::string text;
    Rgb color;
  };
  std::vector<Entry> entries;
  bool has_ding = false, has_dent = false, has_rejected = false;
  for (const auto& d : run.deformations) {
    if (!d.kept) has_rejected = true;
    else if (d.d.type == report::DeformationType::Ding) has_ding = true;
    else has_dent = true;
  }
  if (has_ding) entries.push_back({"ding (kept): box, mark, label", deformationColor(report::DeformationType::Ding)});
  if (has_dent) entries.push_back({"dent (kept): box, mark, label", deformationColor(report::DeformationType::Dent)});
  if (has_rejected) {
    if (run.deformations.size() - run.keptCount() <= 5) {
      entries.push_back({"rejected segment (reason on its label)", rejectedColor()});
    } else {
      std::map<std::string, std::vector<int>> by_reason;
      for (const auto& d : run.deformations)
        if (!d.kept) by_reason[d.d.reason].push_back(d.d.id);
      for (const auto& [reason, ids] : by_reason) {
        std::string tags;
        for (std::size_t k = 0; k < ids.size() && k < 4; ++k) tags += (k ? ", R" : "R") + std::to_string(ids[k]);
        if (ids.size() > 4) tags += ", ... (" + std::to_string(ids.size()) + ")";
        std::string why = reason.size() > 72 ? reason.substr(0, 69) + "..." : reason;
        entries.push_back({"rejected " + tags + ": " + why, rejectedColor()});
      }
    }
  }
  if (scene_.hasLayer(Layer::FeatureVoxels))
    entries.push_back({"feature voxel: s >= threshold", featureVoxelColor()});
  if (!impl_.profile_lines.empty() && scene_.hasLayer(Layer::ProfileLine))
    entries.push_back({"height profile line (close-ups)", profileLineColor()});
  if (!entries.empty()) {
    // Drawn in pixels from the bottom-left corner: a white panel, a square and a line per entry.
    const int font = static_cast<int>(std::lround(base_font * 0.9));
    const int line = static_cast<int>(std::lround(font * 1.45)), pad = static_cast<int>(std::lround(font * 0.6));
    const int x0 = pad, y0 = pad;
    std::size_t longest = 0;
    for (const auto& e : entries) longest = std::max(longest, e.text.size());
    const int box_w = static_cast<int>(2.2 * font + 0.56 * font * static_cast<double>(longest)) + 2 * pad;
    const int box_h = line * static_cast<int>(entries.size()) + 2 * pad - (line - font) ;
    auto addBox = [&](vtkSmartPointer<vtkProp> prop) {
      impl_.legend_box.push_back(prop);
      add(Layer::Legend, prop);
    };
    addBox(rectangle2D(x0, y0, box_w, box_h, {1.0, 1.0, 1.0}, 0.88));
    for (std::size_t i = 0; i < entries.size(); ++i) {
      const int y = y0 + pad + line * static_cast<int>(entries.size() - 1 - i);
      addBox(rectangle2D(x0 + pad, y, font, font, entries[i].color, 1.0));
      auto text = vtkSmartPointer<vtkTextActor>::New();
      text->SetInput(entries[i].text.c_str());
      text->SetDisplayPosition(x0 + pad + static_cast<int>(1.6 * font), y);
      text->GetTextProperty()->SetFontSize(font);
      text->GetTextProperty()->SetColor(0.08, 0.08, 0.1);
      text->GetTextProperty()->SetVerticalJustificationToBottom();
      addBox(text);
    }
  }
}

// Title: what was scanned, what was found, how it was decided.
void InspectionScene::Builder::title() {
  const RunFolder& run = run_;
  const int base_font = base_font_;
  const double threshold = threshold_;
  std::string line1 = run.inputName() + "  -  " + std::to_string(run.keptCount()) + " deformation" +
                      (run.keptCount() == 1 ? "" : "s") + " kept, " +
                      std::to_string(run.deformations.size() - run.keptCount()) + " segment" +
                      (run.deformations.size() - run.keptCount() == 1 ? "" : "s") + " rejected";
  std::string line2;
  if (run.analysis) {
    line2 = "octree level " + std::to_string(run.analysis->level) + " (cell " + fixed(run.analysis->cell_size_mm, 2) +
            " mm), feature where " + run.analysis->metric + " >= " + fixed(threshold, 4) +
            (run.analysis->threshold_method.empty() ? "" : " (" + run.analysis->threshold_method + ")") +
            ", mid-scale on the bar";
  }
  if (run.report.contains("operator")) {
    const auto& op = run.report["operator"];
    if (!line2.empty()) line2 += ",  ";
    line2 += "size range " + fixed(op.value("min_size_mm", 0.0), 0) + "-" + fixed(op.value("max_size_mm", 0.0), 0) + " mm";
  }
  auto title = vtkSmartPointer<vtkTextActor>::New();
  title->SetInput((line1 + (line2.empty() ? "" : "\n" + line2)).c_str());
  title->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
  title->GetPositionCoordinate()->SetValue(0.012, 0.985);
  auto* p = title->GetTextProperty();
  p->SetFontSize(static_cast<int>(std::lround(base_font * 1.1)));
  p->SetColor(0.05, 0.05, 0.08);
  p->SetVerticalJustificationToTop();
  p->SetLineSpacing(1.15);
  p->SetBackgroundColor(1.0, 1.0, 1.0);
  p->SetBackgroundOpacity(0.75);
  impl_.title = title;
  impl_.overview_title = line1 + (line2.empty() ? "" : "\n" + line2);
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
  build.title();
  build.rawCloud();
  for (auto& [layer, list] : impl_->props) impl_->shown[layer] = true;
  setVisible(Layer::RawCloud, false);
  setVisible(Layer::ProfileLine, false);
}

}  // namespace dingdent::viz
