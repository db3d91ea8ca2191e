#include "dingdent/viz/run_thumbnail.h"

#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "page_colouring.h"

namespace dingdent::viz {
namespace {

// An orthographic camera: u right, v up, w towards the viewer; fitted to the mesh's extent.
struct Projection {
  Eigen::Vector3d u, v, w, origin;
  double scale = 1.0;
  int width = 0, height = 0;
  Eigen::Vector3d pixel(const Eigen::Vector3f& p) const {
    const Eigen::Vector3d d = p.cast<double>() - origin;
    return {width / 2.0 + scale * d.dot(u), height / 2.0 - scale * d.dot(v), d.dot(w)};
  }
};

Projection fit(const RunFolder& run, int width, int height) {
  Projection pr;
  pr.width = width, pr.height = height;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::max()), hi = -lo;
  for (const auto& p : run.mesh->vertices) lo = lo.cwiseMin(p.cast<double>()), hi = hi.cwiseMax(p.cast<double>());
  pr.origin = 0.5 * (lo + hi);
  pr.w = Eigen::Vector3d::UnitZ();
  const auto& vp = run.report.value("viewpoint", nlohmann::json());
  if (vp.is_array() && vp.size() == 3) {
    const Eigen::Vector3d toward = Eigen::Vector3d(vp[0].get<double>(), vp[1].get<double>(), vp[2].get<double>()) - pr.origin;
    if (toward.norm() > 1e-9) pr.w = toward.normalized();
  }
  const Eigen::Vector3d helper = std::fabs(pr.w.z()) < 0.9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitY();
  pr.u = helper.cross(pr.w).normalized();
  pr.v = pr.w.cross(pr.u);
  double ext_u = 1e-9, ext_v = 1e-9;
  for (const auto& p : run.mesh->vertices) {
    const Eigen::Vector3d d = p.cast<double>() - pr.origin;
    ext_u = std::max(ext_u, std::fabs(d.dot(pr.u)));
    ext_v = std::max(ext_v, std::fabs(d.dot(pr.v)));
  }
  pr.scale = 0.95 * std::min(width / (2 * ext_u), height / (2 * ext_v));
  return pr;
}

struct Canvas {
  int width, height;
  std::vector<unsigned char> rgb;
  std::vector<double> depth;
  Canvas(int w, int h) : width(w), height(h), rgb(3 * w * h, 244), depth(w * h, -std::numeric_limits<double>::infinity()) {}
  void put(int x, int y, const Rgb& c) {
    for (int k = 0; k < 3; ++k) rgb[3 * (y * width + x) + k] = static_cast<unsigned char>(std::lround(255 * std::clamp(c[k], 0.0, 1.0)));
  }
};

// Fills one triangle with a flat colour, nearest (largest w) fragment wins.
void fillTriangle(Canvas& c, const Eigen::Vector3d (&p)[3], const Rgb& color) {
  const int x0 = std::max(0, static_cast<int>(std::floor(std::min({p[0].x(), p[1].x(), p[2].x()}))));
  const int x1 = std::min(c.width - 1, static_cast<int>(std::ceil(std::max({p[0].x(), p[1].x(), p[2].x()}))));
  const int y0 = std::max(0, static_cast<int>(std::floor(std::min({p[0].y(), p[1].y(), p[2].y()}))));
  const int y1 = std::min(c.height - 1, static_cast<int>(std::ceil(std::max({p[0].y(), p[1].y(), p[2].y()}))));
  const double area = (p[1].x() - p[0].x()) * (p[2].y() - p[0].y()) - (p[2].x() - p[0].x()) * (p[1].y() - p[0].y());
  if (std::fabs(area) < 1e-12) return;
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) {
      const double px = x + 0.5, py = y + 0.5;
      const double b0 = ((p[1].x() - px) * (p[2].y() - py) - (p[2].x() - px) * (p[1].y() - py)) / area;
      const double b1 = ((p[2].x() - px) * (p[0].y() - py) - (p[0].x() - px) * (p[2].y() - py)) / area;
      const double b2 = 1.0 - b0 - b1;
      if (b0 < -1e-9 || b1 < -1e-9 || b2 < -1e-9) continue;
      const double z = b0 * p[0].z() + b1 * p[1].z() + b2 * p[2].z();
      if (z <= c.depth[y * c.width + x]) continue;
      c.depth[y * c.width + x] = z;
      c.put(x, y, color);
    }
}

std::string encodePng(const Canvas& c) {
  vtkNew<vtkImageData> image;
  image->SetDimensions(c.width, c.height, 1);
  image->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
  auto* dst = static_cast<unsigned char*>(image->GetScalarPointer());
  for (int y = 0; y < c.height; ++y)  // VTK's rows go bottom-up
    std::copy_n(&c.rgb[3 * y * c.width], 3 * c.width, dst + 3 * (c.height - 1 - y) * c.width);
  vtkNew<vtkPNGWriter> png;
  png->SetInputData(image);
  png->WriteToMemoryOn();
  png->Write();
  vtkUnsignedCharArray* bytes = png->GetResult();
  if (!bytes || bytes->GetNumberOfValues() == 0) return {};
  return std::string(reinterpret_cast<const char*>(bytes->GetPointer(0)), static_cast<std::size_t>(bytes->GetNumberOfValues()));
}

}  // namespace

std::string runThumbnailPng(const RunFolder& run, int width, int height) {
  if (!run.mesh || run.mesh->triangles.empty() || width < 8 || height < 8) return {};
  const geometry::TriangleMesh& mesh = *run.mesh;
  const Projection pr = fit(run, width, height);
  const detail::SurfaceColouring colouring = detail::chooseColouring(run, /*prefer_deviation=*/false);
  Canvas canvas(width, height);
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const Eigen::Vector3i& f = mesh.triangles[t];
    const Eigen::Vector3d p[3] = {pr.pixel(mesh.vertices[f[0]]), pr.pixel(mesh.vertices[f[1]]), pr.pixel(mesh.vertices[f[2]])};
    double value = 0.0;
    if (colouring.values)
      for (int k = 0; k < 3; ++k) value += (*colouring.values)[f[k]] / 3.0;
    const Rgb base = colouring.colorAt(value);
    // Light from the viewer, both faces: a panel's curvature shows as shading.
    const Eigen::Vector3f n = mesh.faceNormalScaled(t);
    const double shade = n.norm() > 0 ? 0.55 + 0.45 * std::fabs(n.cast<double>().normalized().dot(pr.w)) : 1.0;
    fillTriangle(canvas, p, {base[0] * shade, base[1] * shade, base[2] * shade});
  }
  for (const auto& item : run.deformations) {
    if (!item.kept) continue;
    const Eigen::Vector3d c = pr.pixel(item.d.centroid.cast<float>());
    const Rgb color = deformationColor(item.d.type);
    for (int dy = -3; dy <= 3; ++dy)
      for (int dx = -3; dx <= 3; ++dx) {
        const int x = static_cast<int>(std::lround(c.x())) + dx, y = static_cast<int>(std::lround(c.y())) + dy;
        if (dx * dx + dy * dy > 9 || x < 0 || y < 0 || x >= width || y >= height) continue;
        canvas.put(x, y, dx * dx + dy * dy > 5 ? Rgb{0.1, 0.1, 0.1} : color);
      }
  }
  return encodePng(canvas);
}

}  // namespace dingdent::viz
