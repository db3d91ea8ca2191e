# The viewer's display level of detail on big meshes: clustering time, triangles kept, and the
# time of a snapshot frame with and without it. Not a test: run it by hand (under xvfb-run -a
# for the frame times).
add_executable(bench_display_level bench_display_level.cpp)
target_link_libraries(bench_display_level PRIVATE dingdent::viz dingdent_warnings)
