set(motionsim_synth_test_sources
  human_skeleton_test.cpp
  movement_test.cpp
  synthetic_dataset_test.cpp
  synthetic_dataset_writer_test.cpp
  synth_cli_test.cpp)
# The DTW recovery test needs the warp module's dynamic_time_warp, written in
# parallel; until its source exists the test is left out instead of breaking
# the link of every synth test.
if(EXISTS ${PROJECT_SOURCE_DIR}/src/warp/dynamic_time_warp.cpp)
  list(APPEND motionsim_synth_test_sources synth_dtw_test.cpp)
endif()
motionsim_add_test(synth ${motionsim_synth_test_sources})
target_link_libraries(motionsim_synth_tests PRIVATE nlohmann_json::nlohmann_json)
# The CLI tests run the built executable.
add_dependencies(motionsim_synth_tests motionsim_cli)
