# The octree surface analysis (ours) and the two per-vertex detectors of the baselines and of
# the default chain's second pass: surface variation (analysis.curvature) and the residual
# from a robust local quadric (analysis.residual). They flag; modules/segmentation groups.
dingdent_module(NAME analysis SOURCES
  src/octree_analysis.cpp src/octree_result.cpp src/threshold_selection.cpp src/radix_sort.cpp
  src/robust_statistics.cpp src/curvature_detector.cpp src/residual_detector.cpp src/ripple_fit.cpp
  DEPENDS dingdent::geometry dingdent::common PCL)
