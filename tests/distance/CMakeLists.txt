motionsim_add_test(distance distance_test.cpp)
