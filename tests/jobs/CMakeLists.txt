motionsim_add_test(jobs requests_test.cpp search_report_test.cpp)
