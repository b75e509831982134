motionsim_add_test(core error_test.cpp motion_test.cpp atomic_file_test.cpp motion_arrays_test.cpp motion_subset_test.cpp)
