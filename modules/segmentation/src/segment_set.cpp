#include "dingdent/segmentation/segment_set.h"

#include <algorithm>

namespace dingdent::segmentation {

void appendSegments(SegmentSet& into, const SegmentSet& more) {
  int offset = 0;
  for (const auto& s : into.segments) offset = std::max(offset, s.id);
  into.segments.reserve(into.segments.size() + more.segments.size());
  for (const auto& s : more.segments) {
    into.segments.push_back(s);
    into.segments.back().id = s.id + offset;
  }
  if (into.triangle_segment.size() < more.triangle_segment.size()) into.triangle_segment.resize(more.triangle_segment.size(), 0);
  for (std::size_t t = 0; t < more.triangle_segment.size(); ++t)
    if (into.triangle_segment[t] == 0 && more.triangle_segment[t] != 0) into.triangle_segment[t] = more.triangle_segment[t] + offset;
  into.feature_voxels += more.feature_voxels;
}

}  // namespace dingdent::segmentation
