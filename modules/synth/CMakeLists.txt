dingdent_module(NAME synth SOURCES src/random.cpp src/deformation.cpp src/design_feature.cpp src/panel_surface.cpp src/range_grid.cpp src/scanner_model.cpp src/exact_sampler.cpp src/scene_generator.cpp src/scene_spec_loader.cpp src/npz_model.cpp src/model_height_field.cpp src/corpus_sampler.cpp src/corpus_knobs.cpp src/corpus_redraw.cpp src/corpus_surfaces.cpp src/real_scan_injection.cpp DEPENDS dingdent::common dingdent::geometry dingdent::io dingdent::evaluation yaml-cpp nlohmann_json::nlohmann_json PCL)
# Model files named in scan specs (panel.model.file) resolve against $DINGDENT_DATA_DIR, else
# the checkout's ../shared/data (this build's absolute path, never written into the repository).
find_package(ZLIB REQUIRED)
target_link_libraries(dingdent_synth PRIVATE ZLIB::ZLIB)
get_filename_component(DINGDENT_DEFAULT_DATA_DIR ${CMAKE_SOURCE_DIR}/../shared/data ABSOLUTE)
set_source_files_properties(src/npz_model.cpp PROPERTIES COMPILE_DEFINITIONS "DINGDENT_DEFAULT_DATA_DIR=\"${DINGDENT_DEFAULT_DATA_DIR}\"")

# `cmake --build <build> --target scans`: every scan set into <build>/scans/{chapter,sweep}.
add_custom_target(scans
  COMMAND $<TARGET_FILE:dingdent_app> synth ${CMAKE_SOURCE_DIR}/scans/chapter.yaml --output ${CMAKE_BINARY_DIR}/scans/chapter
  COMMAND $<TARGET_FILE:dingdent_app> synth ${CMAKE_SOURCE_DIR}/scans/sweep.yaml --output ${CMAKE_BINARY_DIR}/scans/sweep
  COMMENT "Synthesizing the scan sets into ${CMAKE_BINARY_DIR}/scans"
  VERBATIM)
add_dependencies(scans dingdent_app)
