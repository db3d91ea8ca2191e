# Inspection: run folders (report.json + mesh.ply) shown in a PCLVisualizer, rendered to PNG,
# plotted with VTK's charts and gathered into report.html. Linked into the app and tests/viz only;
# VTK and PCL visualization headers stay inside src/.
find_package(X11 REQUIRED)
dingdent_module(NAME viz SOURCES
  src/base64.cpp
  src/colors.cpp
  src/display.cpp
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
  src/run_report.cpp
  src/scene_props.cpp
  src/snapshot.cpp
  src/surface_colouring.cpp
  src/viewer_keys.cpp
  src/virtual_display.cpp
  src/vtk_png.cpp
  DEPENDS dingdent::io dingdent::geometry dingdent::report dingdent::common nlohmann_json::nlohmann_json PCL)
target_link_libraries(dingdent_viz PRIVATE X11::X11)
