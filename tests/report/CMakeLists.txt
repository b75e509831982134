motionsim_add_test(report viewer_pages_test.cpp)
# The end-to-end test runs the CLI.
add_dependencies(motionsim_report_tests motionsim_cli)
