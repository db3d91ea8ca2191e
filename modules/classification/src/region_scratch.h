#pragma once
// Per-thread marks over the mesh's vertices for the weighted classifier's floods: an epoch
// per vertex (visited in this flood when equal to the current one) and the vertex's slot in
// the flood's sorted list. Allocated once per thread and compute(), not once per region.
#include <cstdint>
#include <vector>

namespace dingdent::classification {

struct RegionScratch {
  std::vector<std::uint32_t> epoch_of, slot_of;
  std::uint32_t epoch = 0;
  explicit RegionScratch(std::size_t vertices) : epoch_of(vertices, 0), slot_of(vertices, 0) {}
};

}  // namespace dingdent::classification
