dingdent_module(NAME common SOURCES src/log.cpp src/format.cpp src/printable.cpp src/temporary_output.cpp src/stop_signals.cpp src/progress.cpp
                src/parallel.cpp DEPENDS Eigen3::Eigen nlohmann_json::nlohmann_json)
# oneTBB for the parallel loops when available (OpenMP otherwise; see include/dingdent/common/parallel.h).
if(TARGET TBB::tbb)
  target_link_libraries(dingdent_common PRIVATE TBB::tbb)
  target_compile_definitions(dingdent_common PRIVATE DINGDENT_HAVE_TBB)
endif()
