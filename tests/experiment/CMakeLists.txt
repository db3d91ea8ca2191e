dingdent_test(NAME experiment
  SOURCES test_experiment_spec.cpp test_experiment_cli.cpp
  LIBS dingdent::experiment)
add_dependencies(test_experiment dingdent_app)
