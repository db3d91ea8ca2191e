dingdent_module(NAME surface SOURCES src/ball_pivoting.cpp src/spatial_grid.cpp src/laplacian_smoothing.cpp
                src/greedy_projection.cpp src/smoothing_passband.cpp DEPENDS dingdent::filters dingdent::geometry dingdent::common PCL)
