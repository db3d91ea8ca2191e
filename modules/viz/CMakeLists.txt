# Inspection: run folders (report.json + mesh.ply) shown in a PCLVisualizer, rendered to PNG,
# plotted with VTK's charts and gathered into report.html. Linked into the app and tests/viz only;
# VTK and PCL visualization headers stay inside src/.
find_package(X11 REQUIRED)
dingdent_module(NAME viz SOURCES
  src/base64.cpp
  src/colors.cpp
  src/display.cpp
  src/display_mesh.cpp
  src/display_level.cpp
  src/height_profile.cpp
  src/histogram_plot.cpp
  src/inspection_layers.cpp
  src/inspection_scene.cpp
  src/inspection_viewer.cpp
  src/label_layout.cpp
  src/overview_overlay.cpp
  src/point_probe.cpp
  src/profile_plot.cpp
  src/rejection_summary.cpp
  src/run_folder.cpp
  src/run_index.cpp
  src/run_report.cpp
  src/run_thumbnail.cpp
  src/scene_props.cpp
  src/snapshot.cpp
  src/page_colouring.cpp
  src/surface_colouring.cpp
  src/view3d_section.cpp
  src/viewer_keys.cpp
  src/virtual_display.cpp
  src/vtk_png.cpp
  DEPENDS dingdent::io dingdent::geometry dingdent::report dingdent::common nlohmann_json::nlohmann_json PCL)
target_link_libraries(dingdent_viz PRIVATE X11::X11)

# report.html's 3D view: three.js from the npm registry (web/package-lock.json, `npm ci` into
# build/web at build time) and modules/viz/web/view3d.js, compiled in as strings. No npm or no
# network: the build still succeeds and the pages say their 3D view is not available.
find_program(DINGDENT_NPM npm)
set(DINGDENT_WEB_DIR ${CMAKE_BINARY_DIR}/web CACHE INTERNAL "npm ci of web/: node_modules for the page and its browser test")
set(_web_cpp ${CMAKE_CURRENT_BINARY_DIR}/web_sources.cpp)
add_custom_command(OUTPUT ${_web_cpp}
  COMMAND ${CMAKE_COMMAND} -DNPM=${DINGDENT_NPM} -DWEB_SRC=${CMAKE_SOURCE_DIR}/web -DWORK_DIR=${DINGDENT_WEB_DIR}
          -DAPP_JS=${CMAKE_CURRENT_SOURCE_DIR}/web/view3d.js -DOUTPUT=${_web_cpp} -P ${CMAKE_SOURCE_DIR}/cmake/EmbedWebSources.cmake
  DEPENDS ${CMAKE_SOURCE_DIR}/web/package.json ${CMAKE_SOURCE_DIR}/web/package-lock.json
          ${CMAKE_CURRENT_SOURCE_DIR}/web/view3d.js ${CMAKE_SOURCE_DIR}/cmake/EmbedWebSources.cmake
  COMMENT "three.js (npm ci of web/) and view3d.js into web_sources.cpp" VERBATIM)
target_sources(dingdent_viz PRIVATE ${_web_cpp})
