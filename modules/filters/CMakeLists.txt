dingdent_module(NAME filters
  SOURCES src/cloud_filters.cpp src/normal_estimation.cpp src/point_spacing.cpp
  DEPENDS dingdent::geometry dingdent::common PCL)
