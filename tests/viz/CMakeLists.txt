# The inspection tools. Rendering tests need an X display: when DISPLAY is unset they start
# their own Xvfb (and skip, saying so, when Xvfb is not installed).
dingdent_test(NAME viz SOURCES viz_test_support.cpp test_scene.cpp test_report.cpp test_cli.cpp test_run_folder.cpp test_overview.cpp
              LIBS dingdent_test_display dingdent::viz dingdent::pipeline dingdent::io dingdent_pcl nlohmann_json::nlohmann_json)
add_dependencies(test_viz dingdent_app)
