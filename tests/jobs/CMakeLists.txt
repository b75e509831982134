motionsim_add_test(jobs requests_test.cpp search_report_test.cpp text_table_test.cpp retrieval_job_test.cpp
                   retrieval_real_data_test.cpp)
