include(GoogleTest)

# Shared helpers for all test programs (locating test data, temporary dirs).
add_library(motionsim_test_support STATIC support/test_data.cpp)
target_include_directories(motionsim_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(motionsim_test_support PUBLIC
  MOTIONSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  MOTIONSIM_CLI_PATH="$<TARGET_FILE:motionsim_cli>")
target_link_libraries(motionsim_test_support PUBLIC motionsim GTest::gtest GTest::gtest_main motionsim_warnings)

# motionsim_add_test(<module> <sources...>): one test program per module.
function(motionsim_add_test module)
  set(target motionsim_${module}_tests)
  add_executable(${target} ${ARGN})
  target_link_libraries(${target} PRIVATE motionsim_test_support)
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  # The module name is the CTest label, so a subset runs with `ctest -L`.
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 LABELS ${module})
endfunction()

foreach(module core io skeleton rotation correlation distance metrics warp eval synth view report search jobs cli serve fuzz_regressions browser)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
