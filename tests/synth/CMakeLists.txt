motionsim_add_test(synth
  human_skeleton_test.cpp
  movement_test.cpp
  synthetic_dataset_test.cpp
  synthetic_dataset_writer_test.cpp
  synth_cli_test.cpp
  synth_dtw_test.cpp)
target_link_libraries(motionsim_synth_tests PRIVATE nlohmann_json::nlohmann_json)
# The CLI tests run the built executable.
add_dependencies(motionsim_synth_tests motionsim_cli)

# Acceptance of the calibrated default set against the real BCU takes
# (evaluates both, ~10 s): a program and CTest label of its own, `ctest -L calibration`.
motionsim_add_test(calibration calibration_test.cpp)
