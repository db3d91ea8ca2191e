dingdent_test(NAME experiment
  SOURCES test_experiment_spec.cpp test_experiment_cli.cpp test_reliability_plot.cpp
  LIBS dingdent::experiment dingdent_test_display)
add_dependencies(test_experiment dingdent_app)
