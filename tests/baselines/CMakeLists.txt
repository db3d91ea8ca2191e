dingdent_test(NAME baselines
  SOURCES test_baselines.cpp
  LIBS dingdent::baselines dingdent::pipeline)
