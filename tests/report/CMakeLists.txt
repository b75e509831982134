motionsim_add_test(report table1_test.cpp)
