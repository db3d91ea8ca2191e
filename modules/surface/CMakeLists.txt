dingdent_module(NAME surface SOURCES src/ball_pivoting.cpp src/spatial_grid.cpp DEPENDS dingdent::geometry dingdent::common PCL)
