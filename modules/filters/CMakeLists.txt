dingdent_module(NAME filters
  SOURCES src/cloud_filters.cpp src/normal_estimation.cpp src/panel_crown.cpp src/point_spacing.cpp src/scan_noise.cpp src/neighbour_grid.cpp
          src/panel_selection.cpp src/panel_gaps.cpp src/panel_background.cpp src/sensor_frame.cpp src/border_roll.cpp src/range_tails.cpp
  DEPENDS dingdent::geometry dingdent::common PCL)
