#include "surface_test_clouds.h"

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cmath>
#include <random>
#include <vector>

namespace dingdent::test {
namespace {
pcl::PointNormal makePoint(double x, double y, double z, double nx, double ny, double nz) {
  pcl::PointNormal p;
  p.x = float(x); p.y = float(y); p.z = float(z);
  p.normal_x = float(nx); p.normal_y = float(ny); p.normal_z = float(nz);
  p.curvature = 0.0f;
  return p;
}
}  // namespace

CloudPtr makeSphereCloud(std::size_t n, double radius) {
  auto cloud = std::make_shared<Cloud>();
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (std::size_t i = 0; i < n; ++i) {
    const double z = 1.0 - (2.0 * double(i) + 1.0) / double(n);
    const double rr = std::sqrt(std::max(0.0, 1.0 - z * z));
    const double phi = golden * double(i);
    const double x = rr * std::cos(phi), y = rr * std::sin(phi);
    cloud->push_back(makePoint(radius * x, radius * y, radius * z, x, y, z));
  }
  return cloud;
}

CloudPtr makeGridCloud(int n, double h) {
  auto cloud = std::make_shared<Cloud>();
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) cloud->push_back(makePoint(i * h, j * h, 0.0, 0.0, 0.0, 1.0));
  return cloud;
}

CloudPtr makeCurvedPanelCloud(double width, double height, double spacing, double density_ratio, double noise,
                              double bend_radius, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.3, 0.3);
  std::normal_distribution<double> gauss(0.0, noise > 0.0 ? noise : 1.0);
  // Columns: spacing grows linearly with x.
  std::vector<double> xs{0.0};
  while (true) {
    const double x = xs.back();
    const double s = spacing * (1.0 + (density_ratio - 1.0) * x / width);
    if (x + s > width - 0.5 * s) break;
    xs.push_back(x + s);
  }
  xs.push_back(width);
  auto cloud = std::make_shared<Cloud>();
  for (std::size_t c = 0; c < xs.size(); ++c) {
    const double s = spacing * (1.0 + (density_ratio - 1.0) * xs[c] / width);
    const int rows = std::max(2, int(std::lround(height / s)));
    const double sy = height / rows;
    for (int j = 0; j <= rows; ++j) {
      double u = xs[c], v = j * sy;
      if (c > 0 && c + 1 < xs.size()) u += jitter(rng) * s;
      if (j > 0 && j < rows) v += jitter(rng) * sy;
      const double dn = noise > 0.0 ? gauss(rng) : 0.0;
      // Arc length u on a cylinder of radius R around the y axis through (., ., -R).
      const double a = u / bend_radius;
      const double nx = std::sin(a), nz = std::cos(a);
      const double rad = bend_radius + dn;
      cloud->push_back(makePoint(rad * nx, v, rad * nz - bend_radius, nx, 0.0, nz));
    }
  }
  return cloud;
}

}  // namespace dingdent::test
