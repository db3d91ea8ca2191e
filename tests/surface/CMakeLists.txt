dingdent_test(NAME surface SOURCES test_ball_pivoting.cpp test_smoothing.cpp test_greedy_projection.cpp
              test_spatial_grid.cpp surface_test_clouds.cpp LIBS dingdent::surface)
# test_spatial_grid.cpp tests the module's internal grid (modules/surface/src/spatial_grid.h).
target_include_directories(test_surface PRIVATE ${PROJECT_SOURCE_DIR}/modules/surface/src)
# The stage adapters and the `dingdent reconstruct` command (needs the pipeline and the binary).
if(TARGET dingdent_pipeline AND TARGET dingdent_app)
  dingdent_test(NAME surface_pipeline SOURCES test_surface_stages.cpp test_reconstruct_command.cpp
                surface_test_clouds.cpp LIBS dingdent::surface dingdent::pipeline dingdent::io)
  add_dependencies(test_surface_pipeline dingdent_app)
endif()
