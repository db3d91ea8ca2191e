dingdent_test(NAME surface SOURCES test_ball_pivoting.cpp surface_test_clouds.cpp LIBS dingdent::surface)
