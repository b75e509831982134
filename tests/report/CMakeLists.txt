motionsim_add_test(report
  axis_ticks_test.cpp
  claims_table_test.cpp
  report_cli_test.cpp
  table1_test.cpp
  viewer_pages_test.cpp)
target_link_libraries(motionsim_report_tests PRIVATE nlohmann_json::nlohmann_json)
# The end-to-end tests run the CLI.
add_dependencies(motionsim_report_tests motionsim_cli)
