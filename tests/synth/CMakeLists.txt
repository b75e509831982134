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

# Acceptance of the calibrated default set against the real BCU takes
# (evaluates both, ~10 s on a quiet machine). One CTest test running the
# whole program, so the two evaluations run once, under a label of its own:
# `ctest -L calibration`.
add_executable(motionsim_calibration_tests calibration_test.cpp)
target_link_libraries(motionsim_calibration_tests PRIVATE motionsim_test_support)
target_include_directories(motionsim_calibration_tests PRIVATE ${PROJECT_SOURCE_DIR}/src)
add_test(NAME Calibration.DefaultSetAgainstTheRealTakes COMMAND motionsim_calibration_tests)
set_tests_properties(Calibration.DefaultSetAgainstTheRealTakes PROPERTIES LABELS calibration TIMEOUT 600
                     SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
