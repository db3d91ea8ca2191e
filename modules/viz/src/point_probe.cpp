#include "dingdent/viz/point_probe.h"

#include <cmath>
#include <limits>

#include "dingdent/common/format.h"

namespace dingdent::viz {

std::string probePoint(const RunFolder& run, const Eigen::Vector3f& point) {
  auto xyz = [](const Eigen::Vector3f& p) {
    return "(" + fixed(p.x(), 2) + ", " + fixed(p.y(), 2) + ", " + fixed(p.z(), 2) + ") mm";
  };
  if (!run.mesh || run.mesh->vertices.empty()) return xyz(point);
  // One click, one linear pass: 10 M vertices take a few tens of ms, no index to keep.
  std::size_t best = 0;
  float best_d2 = std::numeric_limits<float>::infinity();
  const auto& v = run.mesh->vertices;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const float d2 = (v[i] - point).squaredNorm();
    if (d2 < best_d2) best_d2 = d2, best = i;
  }
  std::string text = xyz(v[best]) + ":";
  if (best < run.vertex_s.size()) text += " s " + fixed(run.vertex_s[best], 4) + ",";
  if (best < run.vertex_deviation.size()) text += " deviation " + fixed(run.vertex_deviation[best], 3) + " mm,";
  if (best < run.vertex_segment.size()) {
    const int segment = static_cast<int>(std::lround(run.vertex_segment[best]));
    if (segment <= 0) {
      text += " no segment";
    } else {
      text += " segment " + std::to_string(segment);
      for (const auto& d : run.deformations)
        if (d.segment == segment)
          text += d.kept ? " = #" + std::to_string(d.d.id) + " " + report::toString(d.d.type) : " (rejected: " + d.d.reason + ")";
    }
  }
  if (text.back() == ',') text.pop_back();
  return text;
}

}  // namespace dingdent::viz
