dingdent_test(NAME surface SOURCES test_ball_pivoting.cpp test_smoothing.cpp test_greedy_projection.cpp surface_test_clouds.cpp LIBS dingdent::surface)
