if(TARGET dingdent_surface)
  add_executable(bench_ball_pivoting bench_ball_pivoting.cpp)
  target_link_libraries(bench_ball_pivoting PRIVATE dingdent::surface dingdent::geometry dingdent_pcl dingdent_warnings)
endif()
