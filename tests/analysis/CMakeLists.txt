dingdent_test(NAME analysis SOURCES test_octree_analysis.cpp test_threshold_selection.cpp test_auto_threshold.cpp
              LIBS dingdent::analysis)
# The stage adapter (needs the pipeline library).
if(TARGET dingdent_pipeline)
  dingdent_test(NAME analysis_pipeline SOURCES test_analysis_stage.cpp LIBS dingdent::analysis dingdent::pipeline)
endif()
