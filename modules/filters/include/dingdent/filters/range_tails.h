#pragma once
// Which side of the surface a scan's stray range errors lie on, read off the scan as it was
// read (before the outlier filter removes them). Used to tell which side is outside when
// nothing else in the input says where the scanner stood and the panel has neither crown nor
// hem (docs/design.md, "Orientation: which side is outside").
//
// Why it is evidence: the errors a range sensor makes away from the surface are mostly
// longer paths, not shorter ones. A mixed pixel at the data's edge averages the panel with
// what lies behind it; light reflected twice, or a stereo match on a farther texture, comes
// back late. So the points that stand well off their neighbours' plane lie mostly behind the
// surface as the scanner saw it, and the scanner stood on the other side.
//
// The method, on at most max_points points picked with a fixed stride: the sample's least
// principal axis g; for each point its `neighbours` nearest others (the module's exact neighbour
// grid, as pcl::KdTreeFLANN finds them), their
// plane's normal turned to g and the point's offset from their coordinate-wise median along
// it; the offsets' robust sigma (1.4826 MAD); the points beyond `sigmas` of it on each side.
// Decided when one side holds at least min_ratio times as many as the other and both together
// at least min_points: the outside is away from the larger tail.
// Measured before it was written, on the validation draw's raw clouds (PLY and XYZ, 45 of
// them, walls and neighbours included): 21 decided, all 21 right; of the 19 whose side the
// last heuristic had to guess, 8 decided, all right.
#include <Eigen/Core>

#include <cstddef>
#include <string>
#include <vector>

#include "dingdent/geometry/cloud_fwd.h"

namespace dingdent::filters {

struct RangeTailSettings {
  std::size_t max_points = 200000;
  int neighbours = 15;
  double sigmas = 4.0;
  double min_ratio = 2.0;
  std::size_t min_points = 30;
};

struct RangeTails {
  bool decided = false;
  Eigen::Vector3f outside = Eigen::Vector3f::UnitZ();  // +-g: away from the larger tail
  std::size_t along = 0, against = 0;                  // points beyond the bound toward +g and -g
  std::string describe() const;
};

// The points the reading uses (at most max_points, a fixed stride over the finite ones): cheap,
// so that a run keeps them and reads them only when nothing before decided.
std::vector<Eigen::Vector3f> rangeTailSample(const Cloud& cloud, std::size_t max_points = RangeTailSettings{}.max_points);
RangeTails readRangeTails(const std::vector<Eigen::Vector3f>& sample, const RangeTailSettings& settings = {});
inline RangeTails readRangeTails(const Cloud& cloud, const RangeTailSettings& settings = {}) {
  return readRangeTails(rangeTailSample(cloud, settings.max_points), settings);
}

}  // namespace dingdent::filters
