# Baseline detectors, for comparison in the same harness: what a PCL user would write
# (surface variation + robust threshold + Euclidean clustering) and a residual map against a
# smooth local reference surface (Doring et al. 2004). Both produce segmentation::SegmentSet.
find_package(PCL 1.12 REQUIRED COMPONENTS segmentation)
dingdent_module(NAME baselines SOURCES
  src/robust_statistics.cpp
  src/vertex_clusters.cpp
  src/curvature_detector.cpp
  src/residual_detector.cpp
  DEPENDS dingdent::geometry dingdent::segmentation dingdent::common PCL)
target_link_libraries(dingdent_baselines PUBLIC ${PCL_SEGMENTATION_LIBRARIES})
