motionsim_add_test(synth
  human_skeleton_test.cpp
  movement_test.cpp
  synthetic_dataset_test.cpp
  synthetic_dataset_writer_test.cpp
  synth_cli_test.cpp
  synth_dtw_test.cpp
  synth_scale_test.cpp
  synthetic_sequence_test.cpp)
target_link_libraries(motionsim_synth_tests PRIVATE nlohmann_json::nlohmann_json)
# The CLI tests run the built executable.
add_dependencies(motionsim_synth_tests motionsim_cli)
