motionsim_add_test(fuzz_regressions fuzz_regressions_test.cpp)
# The index replay shares its harness with fuzz/fuzz_index.cpp.
target_include_directories(motionsim_fuzz_regressions_tests PRIVATE ${PROJECT_SOURCE_DIR}/fuzz)
