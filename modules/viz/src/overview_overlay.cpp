// The 2D overlay laid out per image: numbered deformation labels placed beside their marks by
// label_layout (never over each other, the title, the legend or the colour bar) with leader
// lines, the legend box in the top-right corner, a scale bar in mm and an up arrow.
#include <vtkActor2D.h>
#include <vtkCellArray.h>
#include <vtkPolyDataMapper2D.h>
#include <vtkProperty2D.h>
#include <vtkTextProperty.h>

#include <algorithm>
#include <cmath>

#include "dingdent/common/format.h"
#include "inspection_scene_impl.h"
#include "scene_props.h"

namespace dingdent::viz {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A 2D line set in display pixels (origin bottom-left), rebuilt by each layout.
vtkSmartPointer<vtkActor2D> lines2D(const vtkSmartPointer<vtkPolyData>& poly, const Rgb& color, double width) {
  poly->SetPoints(vtkSmartPointer<vtkPoints>::New());
  poly->SetLines(vtkSmartPointer<vtkCellArray>::New());
  auto mapper = vtkSmartPointer<vtkPolyDataMapper2D>::New();
  mapper->SetInputData(poly);
  auto actor = vtkSmartPointer<vtkActor2D>::New();
  actor->SetMapper(mapper);
  actor->GetProperty()->SetColor(color[0], color[1], color[2]);
  actor->GetProperty()->SetLineWidth(static_cast<float>(width));
  return actor;
}

void addSegment(vtkPolyData* poly, double x0, double y0, double x1, double y1) {
  const vtkIdType a = poly->GetPoints()->InsertNextPoint(x0, y0, 0), b = poly->GetPoints()->InsertNextPoint(x1, y1, 0);
  const vtkIdType ids[2] = {a, b};
  poly->GetLines()->InsertNextCell(2, ids);
}

void clear(vtkPolyData* poly) {
  poly->GetPoints()->Reset();
  poly->GetLines()->Reset();
}

void touched(vtkPolyData* poly) {
  poly->GetPoints()->Modified();
  poly->GetLines()->Modified();
  poly->Modified();
}

// 1, 2 or 5 times a power of ten, the largest not above `mm`.
double niceLength(double mm) {
  const double p = std::pow(10.0, std::floor(std::log10(std::max(mm, 1e-6))));
  for (double f : {5.0, 2.0, 1.0})
    if (f * p <= mm) return f * p;
  return p;
}

// "+Y": the world axis nearest to this direction.
std::string axisName(const Eigen::Vector3d& v) {
  Eigen::Index k = 0;
  v.cwiseAbs().maxCoeff(&k);
  return std::string(v[k] >= 0 ? "+" : "-") + "XYZ"[k];
}

}  // namespace

void InspectionScene::Builder::markerLabels() {
  const RunFolder& run = run_;
  const int font = static_cast<int>(std::lround(base_font_ * 1.0));
  for (std::size_t i = 0; i < run.deformations.size(); ++i) {
    const auto& item = run.deformations[i];
    if (!item.kept) continue;
    const Rgb color = deformationColor(item.d.type);
    const std::string text = std::to_string(item.d.id) + " " + report::toString(item.d.type);
    auto actor = vtkSmartPointer<vtkTextActor>::New();
    actor->SetInput(text.c_str());
    auto* p = actor->GetTextProperty();
    p->SetFontSize(font);
    p->SetBold(true);
    p->SetColor(0.05, 0.05, 0.08);
    p->SetBackgroundColor(1.0, 1.0, 1.0);
    p->SetBackgroundOpacity(0.92);
    p->SetFrame(true);
    p->SetFrameColor(color[0], color[1], color[2]);
    p->SetFrameWidth(2);
    p->SetJustificationToLeft();
    p->SetVerticalJustificationToBottom();
    const Eigen::Vector2d size = detail::textSize(p, text) + Eigen::Vector2d(6, 4);
    impl_.labels.push_back({static_cast<int>(i), item.d.centroid, actor, size.x(), size.y()});
    addLabel(Layer::Deformations, actor);
  }
  if (impl_.labels.empty()) return;
  impl_.leaders = vtkSmartPointer<vtkPolyData>::New();
  addLabel(Layer::Deformations, lines2D(impl_.leaders, {0.1, 0.1, 0.12}, 1.5));
}

void InspectionScene::Builder::scaleAndUp() {
  if (!run_.mesh) return;
  const int font = static_cast<int>(std::lround(base_font_ * 0.9));
  impl_.scale_bar = vtkSmartPointer<vtkPolyData>::New();
  impl_.up_arrow = vtkSmartPointer<vtkPolyData>::New();
  addLabel(Layer::Legend, lines2D(impl_.scale_bar, {0.05, 0.05, 0.08}, 3.0));
  addLabel(Layer::Legend, lines2D(impl_.up_arrow, {0.05, 0.05, 0.08}, 2.0));
  for (auto* text : {&impl_.scale_text, &impl_.up_text}) {
    *text = vtkSmartPointer<vtkTextActor>::New();
    auto* p = (*text)->GetTextProperty();
    p->SetFontSize(font);
    p->SetBold(true);
    p->SetColor(0.05, 0.05, 0.08);
    p->SetBackgroundColor(1.0, 1.0, 1.0);
    p->SetBackgroundOpacity(0.7);
    p->SetVerticalJustificationToBottom();
    addLabel(Layer::Legend, *text);
  }
}

const std::vector<PixelBox>& InspectionScene::labelBoxes() const { return impl_->label_boxes; }

std::vector<PixelBox> InspectionScene::reservedBoxes() const {
  std::vector<PixelBox> r;
  for (const auto& b : {impl_->title_px, impl_->legend_px, impl_->bar_px, impl_->scale_px})
    if (b.x1 > b.x0 && b.y1 > b.y0) r.push_back(b);
  return r;
}

void InspectionScene::layoutOverlay(const CameraPose& pose, int width, int height) {
  Impl& im = *impl_;
  const double W = width, H = height, pad = std::max(6.0, 0.008 * H);
  // Legend: top-right corner.
  const double lx = W - pad - im.legend_w, ly = H - pad - im.legend_h;  // bottom-left origin
  for (auto& piece : im.legend_pieces) {
    if (piece.text) vtkTextActor::SafeDownCast(piece.prop)->SetDisplayPosition(static_cast<int>(lx + piece.x), static_cast<int>(ly + piece.y));
    else vtkActor2D::SafeDownCast(piece.prop)->SetPosition(lx, ly);
  }
  im.legend_px = im.legend_pieces.empty() ? PixelBox{} : PixelBox{lx, pad, W - pad, pad + im.legend_h};
  im.title_px = im.title ? PixelBox{0, 0, 0.008 * W + im.title_size.x() + 4, 0.01 * H + im.title_size.y() + 4} : PixelBox{};
  im.bar_px = im.bar ? PixelBox{kBarX * W, H - (kBarY + kBarH) * H, (kBarX + kBarW) * W, H - kBarY * H} : PixelBox{};

  // Scale bar and up arrow, bottom-left: the length of a nice round number of mm at the
  // distance of the focal point (the panel's plane in the overview).
  if (im.scale_bar) {
    clear(im.scale_bar), clear(im.up_arrow);
    const double dist = (pose.focal - pose.position).norm();
    const double px_per_mm = H / (2.0 * dist * std::tan(0.5 * pose.view_angle_deg * kPi / 180.0));
    const double mm = niceLength(0.14 * W / px_per_mm), len = mm * px_per_mm;
    const double x0 = 2 * pad, y0 = 2 * pad, tick = 0.6 * pad + 3;
    addSegment(im.scale_bar, x0, y0, x0 + len, y0);
    addSegment(im.scale_bar, x0, y0 - tick, x0, y0 + tick);
    addSegment(im.scale_bar, x0 + len, y0 - tick, x0 + len, y0 + tick);
    const std::string scale = fixed(mm, std::max(0, -static_cast<int>(std::floor(std::log10(mm) + 1e-9)))) + " mm";
    im.scale_text->SetInput(scale.c_str());
    im.scale_text->SetDisplayPosition(static_cast<int>(x0), static_cast<int>(y0 + tick + 2));
    const Eigen::Vector2d st = detail::textSize(im.scale_text->GetTextProperty(), scale);
    // The up arrow beside the bar's right end: where the panel's up (world +y laid into it,
    // or +z) points in the image; straight up unless the overview turned the panel to fill.
    const Eigen::Vector3d view = (pose.focal - pose.position).normalized();
    const Eigen::Vector3d screen_right = view.cross(pose.up).normalized(), screen_up = screen_right.cross(view);
    Eigen::Vector2d d(im.up.dot(screen_right), im.up.dot(screen_up));
    if (d.norm() < 1e-6) d = Eigen::Vector2d(0, 1);
    d.normalize();
    const Eigen::Vector2d side(-d.y(), d.x());
    const double ah = 0.06 * H, ax = x0 + len + 3 * pad + 0.5 * ah, ay = y0 + 0.5 * ah;
    const Eigen::Vector2d tail = Eigen::Vector2d(ax, ay) - 0.5 * ah * d, head = Eigen::Vector2d(ax, ay) + 0.5 * ah * d;
    const Eigen::Vector2d barb1 = head - 0.3 * ah * d + 0.15 * ah * side, barb2 = head - 0.3 * ah * d - 0.15 * ah * side;
    addSegment(im.up_arrow, tail.x(), tail.y(), head.x(), head.y());
    addSegment(im.up_arrow, head.x(), head.y(), barb1.x(), barb1.y());
    addSegment(im.up_arrow, head.x(), head.y(), barb2.x(), barb2.y());
    const std::string up = "up " + axisName(im.up);
    im.up_text->SetInput(up.c_str());
    im.up_text->SetDisplayPosition(static_cast<int>(ax + 0.5 * ah + 4), static_cast<int>(y0));
    const Eigen::Vector2d ut = detail::textSize(im.up_text->GetTextProperty(), up);
    touched(im.scale_bar), touched(im.up_arrow);
    im.scale_px = {x0 - tick, H - (y0 + ah + 2), std::max(x0 + std::max(len, st.x()), ax + 0.5 * ah + 4 + ut.x()) + 2, H - (y0 - tick)};
  }

  // Labels: beside their marks, in report order (the most certain first).
  std::vector<LabelRequest> requests;
  std::vector<PixelBox> reserved = reservedBoxes();
  std::vector<std::size_t> shown;
  for (std::size_t k = 0; k < im.labels.size(); ++k) {
    bool in_front = false;
    const Eigen::Vector2d at = project(pose, width, height, im.labels[k].at, &in_front);
    const bool inside = in_front && at.x() >= 0 && at.x() <= W && at.y() >= 0 && at.y() <= H;
    im.labels[k].text->SetVisibility(inside && visible(Layer::Deformations));
    if (!inside) continue;
    requests.push_back({at, im.labels[k].width, im.labels[k].height});
    reserved.push_back({at.x() - 7, at.y() - 7, at.x() + 7, at.y() + 7});  // keep the marks clear
    shown.push_back(k);
  }
  im.label_boxes = placeLabels(requests, W, H, reserved);
  if (im.leaders) clear(im.leaders);
  for (std::size_t j = 0; j < shown.size(); ++j) {
    const PixelBox& b = im.label_boxes[j];
    im.labels[shown[j]].text->SetDisplayPosition(static_cast<int>(std::lround(b.x0 + 3)), static_cast<int>(std::lround(H - b.y1 + 2)));
    const Eigen::Vector2d a = requests[j].anchor, e = b.nearest(a);
    // From just outside the mark, so the line never hides the mark's colour.
    if ((e - a).norm() > 10.0) {
      const Eigen::Vector2d from = a + 7.0 * (e - a).normalized();
      addSegment(im.leaders, from.x(), H - from.y(), e.x(), H - e.y());
    }
  }
  if (im.leaders) touched(im.leaders);
}

}  // namespace dingdent::viz
