motionsim_add_test(cli exit_codes_test.cpp bad_input_test.cpp compare_test.cpp align_test.cpp view_test.cpp takes_test.cpp
                   index_test.cpp search_test.cpp info_test.cpp version_test.cpp
                   index_evaluate_test.cpp)
