#include "dingdent/pipeline/stage_registry.h"

// One declaration and one call per stage type; each is defined in pipelines/stages/.
namespace dingdent::pipeline::stages {
void registerFiltersCropBox(StageRegistry&);
void registerFiltersPassthrough(StageRegistry&);
void registerFiltersStatisticalOutlier(StageRegistry&);
void registerFiltersRadiusOutlier(StageRegistry&);
void registerFiltersVoxelGrid(StageRegistry&);
void registerFiltersPanel(StageRegistry&);
void registerFiltersMls(StageRegistry&);
void registerFiltersNormals(StageRegistry&);
void registerWritersPly(StageRegistry&);
void registerWritersPcd(StageRegistry&);
void registerSurfaceBallPivoting(StageRegistry&);
void registerSurfaceLaplacian(StageRegistry&);
void registerSurfaceRipple(StageRegistry&);
void registerSurfaceGreedyProjection(StageRegistry&);
void registerAnalysisOctree(StageRegistry&);
void registerAnalysisCurvature(StageRegistry&);
void registerAnalysisResidual(StageRegistry&);
void registerSegmentationBlobs(StageRegistry&);
void registerClassificationPointCount(StageRegistry&);
void registerClassificationWeighted(StageRegistry&);
void registerClassificationBounds(StageRegistry&);
}  // namespace dingdent::pipeline::stages

namespace dingdent::pipeline {

void registerBuiltinStages(StageRegistry& registry) {
  using namespace stages;
  registerFiltersCropBox(registry);
  registerFiltersPassthrough(registry);
  registerFiltersStatisticalOutlier(registry);
  registerFiltersRadiusOutlier(registry);
  registerFiltersVoxelGrid(registry);
  registerFiltersPanel(registry);
  registerFiltersMls(registry);
  registerFiltersNormals(registry);
  registerWritersPly(registry);
  registerWritersPcd(registry);
  registerSurfaceBallPivoting(registry);
  registerSurfaceLaplacian(registry);
  registerSurfaceRipple(registry);
  registerSurfaceGreedyProjection(registry);
  registerAnalysisOctree(registry);
  registerAnalysisCurvature(registry);
  registerAnalysisResidual(registry);
  registerSegmentationBlobs(registry);
  registerClassificationPointCount(registry);
  registerClassificationWeighted(registry);
  registerClassificationBounds(registry);
}

}  // namespace dingdent::pipeline
