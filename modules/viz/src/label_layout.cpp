#include "dingdent/viz/label_layout.h"

#include <algorithm>
#include <cmath>

namespace dingdent::viz {

Eigen::Vector2d PixelBox::nearest(const Eigen::Vector2d& p) const {
  return {std::clamp(p.x(), x0, x1), std::clamp(p.y(), y0, y1)};
}

namespace {
constexpr double kPi = 3.14159265358979323846;

bool isFree(const PixelBox& b, double width, double height, const std::vector<PixelBox>& taken, double gap) {
  if (b.x0 < 0 || b.y0 < 0 || b.x1 > width || b.y1 > height) return false;
  for (const auto& t : taken)
    if (b.overlaps(t, gap)) return false;
  return true;
}

PixelBox boxAt(const Eigen::Vector2d& centre, const LabelRequest& l) {
  return {centre.x() - 0.5 * l.width, centre.y() - 0.5 * l.height, centre.x() + 0.5 * l.width, centre.y() + 0.5 * l.height};
}
}  // namespace

std::vector<PixelBox> placeLabels(const std::vector<LabelRequest>& labels, double width, double height,
                                  const std::vector<PixelBox>& reserved, double gap) {
  std::vector<PixelBox> taken = reserved, placed;
  placed.reserve(labels.size());
  const double reach = 0.35 * std::max(width, height);
  for (const auto& l : labels) {
    bool done = false;
    // First ring: the label just above-right of its marker, as a reader expects it.
    const double step = std::max(4.0, 0.6 * l.height);
    for (double r = 0.5 * l.height + 6.0; r <= reach && !done; r += step) {
      for (int k = 0; k < 12 && !done; ++k) {
        const double a = kPi / 4.0 + 2.0 * kPi * k / 12.0;  // starting up-right (image y grows down)
        const Eigen::Vector2d c = l.anchor + Eigen::Vector2d(std::cos(a) * (r + 0.5 * l.width), -std::sin(a) * r);
        const PixelBox b = boxAt(c, l);
        if (isFree(b, width, height, taken, gap)) placed.push_back(b), done = true;
      }
    }
    // Fallback: a column down the edge nearer the anchor, then the other one.
    for (int side = 0; side < 2 && !done; ++side) {
      const bool left = (l.anchor.x() < 0.5 * width) == (side == 0);
      const double x0 = left ? gap : width - gap - l.width;
      for (double y = gap; y + l.height <= height && !done; y += 0.5 * l.height) {
        const PixelBox b{x0, y, x0 + l.width, y + l.height};
        if (isFree(b, width, height, taken, gap)) placed.push_back(b), done = true;
      }
    }
    // Nowhere at all (more labels than the image holds): at the anchor, clamped; the caller
    // shows fewer labels long before this.
    if (!done) {
      const Eigen::Vector2d c(std::clamp(l.anchor.x(), 0.5 * l.width, width - 0.5 * l.width),
                              std::clamp(l.anchor.y(), 0.5 * l.height, height - 0.5 * l.height));
      placed.push_back(boxAt(c, l));
    }
    taken.push_back(placed.back());
  }
  return placed;
}

}  // namespace dingdent::viz
