#include "dingdent/synth/exact_sampler.h"

#include <cmath>
#include <stdexcept>

namespace dingdent::synth {

RangeGrid ExactSampler::sample(const PanelSurface& surface) const {
  if (!(spacing_mm_ > 0.0)) throw std::invalid_argument("exact sampling spacing_mm must be positive");
  const Eigen::Vector2d size = surface.outline().size_mm;
  const int nx = static_cast<int>(std::round(size.x() / spacing_mm_)) + 1;
  const int ny = static_cast<int>(std::round(size.y() / spacing_mm_)) + 1;
  if (static_cast<double>(nx) * ny > 4.0e7) throw std::invalid_argument("exact sampling grid too large; raise spacing_mm");
  RangeGrid grid;
  grid.resize(nx, ny);
  grid.footprint_per_mm = 0.0;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const Eigen::Vector2d xy(-0.5 * size.x() + size.x() * i / (nx - 1), -0.5 * size.y() + size.y() * j / (ny - 1));
      if (!surface.contains(xy)) continue;
      const std::size_t k = grid.index(i, j);
      grid.points[k] = grid.ideal[k] = surface.point(xy);
      grid.normals[k] = surface.normal(xy);
      grid.valid[k] = 1;
    }
  return grid;
}

}  // namespace dingdent::synth
