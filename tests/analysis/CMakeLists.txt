dingdent_test(NAME analysis SOURCES test_octree_analysis.cpp test_threshold_selection.cpp test_auto_threshold.cpp
              LIBS dingdent::analysis)
# The stage adapters and the per-vertex detectors through them (need the pipeline library).
if(TARGET dingdent_pipeline)
  dingdent_test(NAME analysis_pipeline SOURCES test_analysis_stage.cpp test_baseline_detectors.cpp test_bounds_decision.cpp
                test_ripple.cpp
                LIBS dingdent::analysis dingdent::segmentation dingdent::pipeline)
endif()
