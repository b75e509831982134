motionsim_add_test(eval
  statistics_test.cpp
  pair_sets_test.cpp
  takes_test.cpp
  labels_test.cpp
  bootstrap_test.cpp
  map_walk_test.cpp
  claims_test.cpp
  duplicates_test.cpp
  evaluate_cli_test.cpp
  evaluate_library_cli_test.cpp
  evaluation_steps_test.cpp
  variation_test.cpp
  measure_cli_test.cpp)
target_link_libraries(motionsim_eval_tests PRIVATE nlohmann_json::nlohmann_json)
# The end-to-end tests run the CLI.
add_dependencies(motionsim_eval_tests motionsim_cli)
