// classification.point_count: the chapter's classifier (classification_stage.h has what it
// shares with classification.weighted).
#include "classification_stage.h"

namespace dingdent::pipeline::stages {

void registerClassificationPointCount(StageRegistry& registry) {
  registry.add(makeStageInfo<Classify<classification::CertaintyMethod::PointCount>>(
      "classification.point_count",
      "The chapter's classifier: a least-squares plane through the points around each segment, normal toward the outside; "
      "majority of points above: ding, below: dent; certainty = the majority fraction.",
      classifyParams("plane"), DataKind::Mesh | DataKind::Segments, bits(DataKind::Deformations), false));
}

}  // namespace dingdent::pipeline::stages
