// classification.weighted: ours (classification_stage.h has what it shares with
// classification.point_count).
#include "classification_stage.h"

namespace dingdent::pipeline::stages {

void registerClassificationWeighted(StageRegistry& registry) {
  registry.add(makeStageInfo<Classify<classification::CertaintyMethod::Weighted>>(
      "classification.weighted",
      "Like classification.point_count, against a reference refitted without the ring points off it, on heights smoothed "
      "over the mesh: the regions standing out of the noise band are separated where the surface between them rises above "
      "half their depth (two dents side by side, a ding beside a dent: two answers); each region's certainty = 0.5 + 0.5 x "
      "(its side's share of the volume within its width) x (significance of its depth over the noise).",
      weightedParams(), DataKind::Mesh | DataKind::Segments, bits(DataKind::Deformations), false));
}

}  // namespace dingdent::pipeline::stages
