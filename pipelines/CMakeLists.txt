# The stage chain engine and the stage adapters: one library, so tests can run chains
# without the command line.
# Listed, not globbed: a half-written file of someone else's must not break the build.
set(DINGDENT_STAGE_SOURCES
  stages/stage_support.cpp
  stages/filters_crop_box.cpp stages/filters_passthrough.cpp stages/filters_statistical_outlier.cpp
  stages/filters_radius_outlier.cpp stages/filters_voxel_grid.cpp stages/filters_panel.cpp stages/filters_mls.cpp stages/filters_normals.cpp
  stages/writers_ply.cpp stages/writers_pcd.cpp
  stages/surface_ball_pivoting.cpp stages/surface_laplacian.cpp stages/surface_greedy_projection.cpp stages/surface_ripple.cpp
  stages/analysis_octree.cpp stages/analysis_curvature.cpp stages/analysis_residual.cpp
  stages/segmentation_blobs.cpp stages/classification_point_count.cpp stages/classification_weighted.cpp
  stages/classification_bounds.cpp
)

# config/default.yaml compiled in, so `dingdent run` works from any folder.
set(DEFAULT_CHAIN_FILE ${CMAKE_SOURCE_DIR}/config/default.yaml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${DEFAULT_CHAIN_FILE})
file(READ ${DEFAULT_CHAIN_FILE} DINGDENT_DEFAULT_CHAIN_YAML)
configure_file(src/default_chain.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/default_chain.cpp @ONLY)
# config/models/certainty.yaml (the certainty model fitted on the corpus's train split) compiled in too.
set(CERTAINTY_MODEL_FILE ${CMAKE_SOURCE_DIR}/config/models/certainty.yaml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CERTAINTY_MODEL_FILE})
file(READ ${CERTAINTY_MODEL_FILE} DINGDENT_CERTAINTY_YAML)
configure_file(src/builtin_certainty.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/builtin_certainty.cpp @ONLY)

add_library(dingdent_pipeline STATIC
  src/parameters.cpp src/data_kind.cpp src/run_context.cpp src/stage_registry.cpp src/chain.cpp
  src/chain_runner.cpp src/scan_run.cpp src/outside.cpp src/builtin_stages.cpp src/memory_estimate.cpp
  src/certainty_model_file.cpp src/unit_plausibility.cpp ${CMAKE_CURRENT_BINARY_DIR}/default_chain.cpp ${CMAKE_CURRENT_BINARY_DIR}/builtin_certainty.cpp
  ${DINGDENT_STAGE_SOURCES})
add_library(dingdent::pipeline ALIAS dingdent_pipeline)
target_include_directories(dingdent_pipeline PUBLIC include PRIVATE stages)
target_link_libraries(dingdent_pipeline
  PUBLIC dingdent::geometry dingdent::common dingdent::report dingdent::filters nlohmann_json::nlohmann_json
  PRIVATE dingdent::io yaml-cpp dingdent_pcl dingdent_warnings)
foreach(extra surface analysis segmentation classification synth evaluation)
  if(TARGET dingdent_${extra})
    target_link_libraries(dingdent_pipeline PUBLIC dingdent_${extra})
  endif()
endforeach()

set(DINGDENT_APP_SOURCES
  app/main.cpp app/option_values.cpp app/text_file.cpp app/command_fit_certainty.cpp app/command_run.cpp app/command_validate.cpp app/command_stages.cpp
  app/command_synth.cpp app/command_evaluate.cpp app/command_evaluate_suite.cpp
  app/command_reconstruct.cpp app/command_batch.cpp app/batch_support.cpp app/batch_watch.cpp app/command_merge.cpp
  app/command_view.cpp app/command_snapshot.cpp
  app/command_experiment.cpp
)
add_executable(dingdent_app ${DINGDENT_APP_SOURCES})
set_target_properties(dingdent_app PROPERTIES OUTPUT_NAME dingdent)
target_link_libraries(dingdent_app PRIVATE dingdent::pipeline dingdent::viz dingdent::experiment dingdent::cluster dingdent::io dingdent::filters dingdent_pcl dingdent_warnings)
if(TARGET CLI11::CLI11)
  target_link_libraries(dingdent_app PRIVATE CLI11::CLI11)
endif()
