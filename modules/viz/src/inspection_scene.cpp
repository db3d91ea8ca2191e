#include "dingdent/viz/inspection_scene.h"

#include <vtkCamera.h>
#include <vtkRendererCollection.h>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

#include "dingdent/common/format.h"
#include "inspection_scene_impl.h"

namespace dingdent::viz {
namespace {
constexpr double kPi = 3.14159265358979323846;
}  // namespace

const char* layerName(Layer layer) {
  switch (layer) {
    case Layer::Surface: return "surface coloured by s";
    case Layer::FeatureVoxels: return "feature voxels";
    case Layer::Deformations: return "deformations";
    case Layer::Rejected: return "rejected segments";
    case Layer::RawCloud: return "raw input cloud";
    case Layer::Legend: return "colour bar and legend";
    case Layer::Title: return "title";
    case Layer::ProfileLine: return "profile lines";
  }
  return "?";
}

std::size_t InspectionScene::displayTriangles() const { return impl_->display_triangles; }

InspectionScene::InspectionScene() : impl_(std::make_unique<Impl>()) {}
InspectionScene::~InspectionScene() = default;

bool InspectionScene::hasLayer(Layer layer) const {
  auto it = impl_->props.find(layer);
  return it != impl_->props.end() && !it->second.empty();
}

bool InspectionScene::visible(Layer layer) const {
  auto it = impl_->shown.find(layer);
  return it != impl_->shown.end() && it->second;
}

void InspectionScene::setVisible(Layer layer, bool on) {
  impl_->shown[layer] = on;
  if (layer == Layer::ProfileLine) {
    for (std::size_t i = 0; i < impl_->profile_lines.size(); ++i)
      if (impl_->profile_lines[i])
        impl_->profile_lines[i]->SetVisibility(on && (impl_->focus < 0 || impl_->focus == static_cast<int>(i)));
    return;
  }
  for (auto& p : impl_->props[layer]) p->SetVisibility(on);
}

void InspectionScene::setLegendBoxVisible(bool on) {
  for (auto& p : impl_->legend_box) p->SetVisibility(on && visible(Layer::Legend));
}

void InspectionScene::setFocus(int index) {
  impl_->focus = index;
  if (impl_->title) {
    std::string text = impl_->overview_title;
    if (index >= 0 && index < static_cast<int>(run_->deformations.size())) {
      const auto& d = run_->deformations[static_cast<std::size_t>(index)].d;
      text = "#" + std::to_string(d.id) + " " + report::toString(d.type) + ", certainty " + fixed(d.certainty, 3) + ":  " +
             fixed(d.width_mm, 1) + " x " + fixed(d.height_mm, 1) + " mm, depth " + fixed(d.depth_mm, 2) + " mm\nat (" +
             fixed(d.centroid.x(), 1) + ", " + fixed(d.centroid.y(), 1) + ", " + fixed(d.centroid.z(), 1) + ") mm in " +
             run_->inputName() + ";  black line: the height profile";
    }
    impl_->title->SetInput(text.c_str());
  }
  setVisible(Layer::ProfileLine, visible(Layer::ProfileLine));
}


CameraPose InspectionScene::overviewCamera(double aspect) const {
  CameraPose pose;
  Eigen::Vector3d dir = impl_->normal;  // toward the camera: the panel's outside
  if (impl_->viewpoint && (*impl_->viewpoint - impl_->center).dot(dir) < 0) dir = -dir;
  Eigen::Vector3d up0 = impl_->up - impl_->up.dot(dir) * dir;
  if (up0.norm() < 1e-6) up0 = dir.unitOrthogonal();
  up0.normalize();
  const Eigen::Vector3d right0 = up0.cross(dir).normalized();
  // The panel goes into the part of the image left of the legend column and below the title
  // strip, with a small margin; its nearest point (z1) must fit as well as the plane.
  const double use_w = kColumnX - 0.02, top = 0.075, use_h = 1.0 - top - 0.02;
  struct Extent {
    double r0 = 1e300, r1 = -1e300, u0 = 1e300, u1 = -1e300, z1 = 0.0;
    double fill(double aspect, double w, double h) const {  // image share per unit size, larger is better
      return std::min(w * aspect / std::max(r1 - r0, 1e-9), h / std::max(u1 - u0, 1e-9));
    }
  };
  auto extent = [&](const Eigen::Vector3d& right, const Eigen::Vector3d& up) {
    Extent e;
    for (const auto& p : impl_->extent_points) {
      const Eigen::Vector3d q = p - impl_->center;
      e.r0 = std::min(e.r0, q.dot(right)), e.r1 = std::max(e.r1, q.dot(right));
      e.u0 = std::min(e.u0, q.dot(up)), e.u1 = std::max(e.u1, q.dot(up));
      e.z1 = std::max(e.z1, q.dot(dir));
    }
    if (impl_->extent_points.empty()) e.r0 = e.u0 = -1, e.r1 = e.u1 = 1, e.z1 = 0;
    return e;
  };
  // Turned in the image plane when that fills the frame clearly better (a crop cut at 45
  // degrees to the world axes is a diamond upright, a rectangle turned): the up arrow then
  // shows where world up went.
  Eigen::Vector3d up = up0, right = right0;
  Extent best = extent(right0, up0);
  const double upright = best.fill(aspect, use_w, use_h);
  for (int deg = 3; deg < 180; deg += 3) {
    const double a = deg * kPi / 180.0;
    const Eigen::Vector3d u = std::cos(a) * up0 + std::sin(a) * right0, r = u.cross(dir).normalized();
    const Extent e = extent(r, u);
    if (e.fill(aspect, use_w, use_h) > 1.15 * upright && e.fill(aspect, use_w, use_h) > best.fill(aspect, use_w, use_h))
      best = e, up = u, right = r;
  }
  const double r0 = best.r0, r1 = best.r1, u0 = best.u0, u1 = best.u1, z1 = best.z1;
  const double half_w = 0.5 * (r1 - r0), half_h = 0.5 * (u1 - u0);
  const double t = std::tan(0.5 * pose.view_angle_deg * kPi / 180.0);
  const double dist = std::max(half_h / (t * use_h), half_w / (t * aspect * use_w)) + z1;
  const double vis_h = 2.0 * t * (dist - z1), vis_w = vis_h * aspect;
  Eigen::Vector3d focal = impl_->center + right * (0.5 * (r0 + r1)) + up * (0.5 * (u0 + u1));
  // Shift so the panel's box centre lands in the middle of that part, not of the image.
  focal -= right * ((0.01 + 0.5 * use_w - 0.5) * vis_w) + up * ((0.5 - top - 0.5 * use_h) * vis_h);
  pose.focal = focal;
  pose.position = focal + dir * dist;
  pose.up = up;
  return pose;
}

CameraPose InspectionScene::closeUpCamera(int index, double aspect) const {
  const auto& d = run_->deformations.at(static_cast<std::size_t>(index)).d;
  CameraPose pose;
  const Eigen::Vector3d n = d.normal.norm() > 1e-9 ? d.normal.normalized() : impl_->normal;
  Eigen::Vector3d up = impl_->up - impl_->up.dot(n) * n;
  if (up.norm() < 1e-6) up = n.unitOrthogonal();
  up.normalize();
  const double tilt = 35.0 * kPi / 180.0;
  const Eigen::Vector3d dir = std::cos(tilt) * n - std::sin(tilt) * up;
  const Eigen::Vector3d cam_up = (std::cos(tilt) * up + std::sin(tilt) * n).normalized();
  const double r = std::max({d.width_mm, d.height_mm, 0.5 * (d.bbox_max - d.bbox_min).norm(), 2.0});
  const double t = std::tan(0.5 * pose.view_angle_deg * kPi / 180.0);
  const double dist = 1.25 * r / (t * std::min(1.0, aspect));
  pose.focal = d.centroid;
  pose.position = d.centroid + dir * dist;
  pose.up = cam_up;
  return pose;
}

void InspectionScene::applyCamera(pcl::visualization::PCLVisualizer& viewer, const CameraPose& pose) {
  vtkRenderer* renderer = viewer.getRendererCollection()->GetFirstRenderer();
  vtkCamera* cam = renderer->GetActiveCamera();
  cam->SetFocalPoint(pose.focal.x(), pose.focal.y(), pose.focal.z());
  cam->SetPosition(pose.position.x(), pose.position.y(), pose.position.z());
  cam->SetViewUp(pose.up.x(), pose.up.y(), pose.up.z());
  cam->SetViewAngle(pose.view_angle_deg);
  renderer->ResetCameraClippingRange();
}

Eigen::Vector2d InspectionScene::project(const CameraPose& pose, int width, int height, const Eigen::Vector3d& point,
                                         bool* in_front) {
  const Eigen::Vector3d v = (pose.focal - pose.position).normalized();
  const Eigen::Vector3d right = v.cross(pose.up).normalized();
  const Eigen::Vector3d up = right.cross(v);
  const Eigen::Vector3d q = point - pose.position;
  const double z = q.dot(v);
  if (in_front) *in_front = z > 0;
  const double t = std::tan(0.5 * pose.view_angle_deg * kPi / 180.0);
  const double aspect = static_cast<double>(width) / std::max(1, height);
  const double nx = q.dot(right) / (z * t * aspect), ny = q.dot(up) / (z * t);
  return {(nx + 1.0) * 0.5 * width, (1.0 - (ny + 1.0) * 0.5) * height};
}

}  // namespace dingdent::viz
