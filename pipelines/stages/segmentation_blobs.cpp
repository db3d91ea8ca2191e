#include "dingdent/segmentation/blob_segmentation.h"

#include "dingdent/common/error.h"
#include "stage_support.h"

namespace dingdent::pipeline::stages {
namespace {
struct Blobs {
  Parameters p;
  explicit Blobs(const Parameters& params) : p(params) {}
  void run(RunContext& context) {
    if (!context.data.mesh || !context.data.analysis) throw InputError("segmentation.blobs", "needs a mesh and its octree analysis");
    segmentation::BlobSegmentation blobs;
    blobs.setInputMesh(context.data.mesh);
    blobs.setAnalysis(context.data.analysis);
    if (!p.isAuto("level")) blobs.setSegmentationLevel(static_cast<int>(p.getDouble("level")));
    blobs.setLevelOffset(static_cast<int>(p.getInt("level_offset")));
    blobs.setBoundaryMode(p.getString("boundary") == "edge" ? segmentation::BoundaryMode::Edge : segmentation::BoundaryMode::Ring);
    auto segments = std::make_shared<segmentation::SegmentSet>();
    blobs.compute(*segments);
    auto& report = context.stageReport();
    report["level"] = segments->level;
    report["cell_mm"] = segments->cell_size;
    report["feature_voxels"] = segments->feature_voxels;
    report["segments"] = segments->segments.size();
    setSegments(context, segments);
  }
};
}  // namespace

void registerSegmentationBlobs(StageRegistry& registry) {
  ParamSpec level = ParamSpec::realAuto("level", "segmentation level Ls (0 = root); auto: the analysis level minus level_offset", 0, 21);
  registry.add(makeStageInfo<Blobs>(
      "segmentation.blobs",
      "Groups the analysis's feature nodes into 26-connected blobs of voxels at the segmentation level; each blob is a "
      "segment with its triangles, vertices and surrounding points.",
      {level, ParamSpec::integer("level_offset", 1, "how many levels coarser than the analysis level, when level is auto", 0, 6),
       ParamSpec::choice("boundary", "ring", {"ring", "edge"},
                         "points for the reference plane: ring = the mesh in the voxels just around the segment; "
                         "edge = the segment's own border vertices (the chapter)")},
      DataKind::Mesh | DataKind::Analysis, bits(DataKind::Segments), false));
}

}  // namespace dingdent::pipeline::stages
