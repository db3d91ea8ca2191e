# The inspection tools. Rendering tests need an X display: when DISPLAY is unset they start
# their own Xvfb (and skip, saying so, when Xvfb is not installed).
dingdent_test(NAME viz SOURCES viz_test_support.cpp test_scene.cpp test_report.cpp test_cli.cpp test_run_folder.cpp test_display_mesh.cpp test_view3d.cpp test_batch_index.cpp test_experiment_index.cpp test_overview.cpp
              LIBS dingdent_test_display dingdent::viz dingdent::pipeline dingdent::io dingdent_pcl nlohmann_json::nlohmann_json)
add_dependencies(test_viz dingdent_app)

# report.html's 3D view in headless Chromium (browser/test_report_page.cjs, playwright-core and
# pngjs from web/'s npm ci). Never a skip: without node, Chromium, the npm packages or three.js
# in the build it fails, saying which; scripts/test installs nodejs, npm and chromium.
find_program(DINGDENT_NODE NAMES node nodejs)
find_program(DINGDENT_CHROMIUM NAMES chromium chromium-browser)
add_test(NAME viz.browser_report_page
         COMMAND ${CMAKE_COMMAND} -DNODE=${DINGDENT_NODE} -DCHROMIUM=${DINGDENT_CHROMIUM}
                 -DNODE_MODULES=${DINGDENT_WEB_DIR}/node_modules -DDINGDENT=$<TARGET_FILE_DIR:dingdent_app>/dingdent
                 -DSCRIPT=${CMAKE_CURRENT_SOURCE_DIR}/browser/test_report_page.cjs -DWORK=${CMAKE_BINARY_DIR}/tests/browser_report_page
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/browser/run_browser_test.cmake)
set_tests_properties(viz.browser_report_page PROPERTIES LABELS "viz;browser" TIMEOUT 600)
