# Experiments: chains x scan sets x parameter sweeps, run as `dingdent run` worker processes,
# resumable, scored with the evaluation module, tabulated and plotted (VTK charts, in a forked
# child so a display problem never takes the experiment down).
dingdent_module(NAME experiment SOURCES
  src/experiment_spec.cpp
  src/chain_variant.cpp
  src/run_plan.cpp
  src/run_shards.cpp
  src/process_pool.cpp
  src/experiment_runner.cpp
  src/result_table.cpp
  src/chart_png.cpp
  src/sweep_plot.cpp
  src/reliability_plot.cpp
  DEPENDS dingdent::evaluation dingdent::common dingdent::cluster dingdent::viz nlohmann_json::nlohmann_json yaml-cpp PCL)
