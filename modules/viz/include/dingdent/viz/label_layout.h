#pragma once
// Where the overview's deformation labels go: beside their markers, never over each other
// nor over the reserved parts of the image (title, legend, colour bar), each joined to its
// marker by a leader line when it had to move away from it. Pixels, origin top-left.
#include <Eigen/Core>

#include <vector>

namespace dingdent::viz {

struct PixelBox {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // x0 <= x1, y0 <= y1
  bool overlaps(const PixelBox& o, double gap = 0.0) const {
    return x0 < o.x1 + gap && o.x0 < x1 + gap && y0 < o.y1 + gap && o.y0 < y1 + gap;
  }
  Eigen::Vector2d centre() const { return {0.5 * (x0 + x1), 0.5 * (y0 + y1)}; }
  // The point of the box nearest to p (p itself when inside): where a leader line ends.
  Eigen::Vector2d nearest(const Eigen::Vector2d& p) const;
};

struct LabelRequest {
  Eigen::Vector2d anchor;  // the marker, pixels
  double width = 0, height = 0;
};

// Greedy, in the order given (put the important ones first): each label takes the first free
// spot on rings of growing distance around its anchor, tried in 12 directions; when the image
// has no free spot within reach, the first free slot of a column down the left or right edge.
// Boxes stay inside [0, width] x [0, height], clear of `reserved` and of each other by `gap`.
std::vector<PixelBox> placeLabels(const std::vector<LabelRequest>& labels, double width, double height,
                                  const std::vector<PixelBox>& reserved, double gap = 3.0);

}  // namespace dingdent::viz
