# Examples: single-file programs, each also built and run as a test.
foreach(example score_a_pair align_and_score)
  add_executable(example_${example} ${example}.cpp)
  target_link_libraries(example_${example} PRIVATE motionsim motionsim_warnings)
  add_test(NAME example.${example} COMMAND example_${example})
endforeach()

# A consumer project that finds the installed package with
# find_package(motionsim CONFIG): install into a scratch prefix, configure,
# build and run it. (Not in sanitizer builds: the installed static library
# would need the consumer to link the sanitizer runtimes too.)
if(NOT MOTIONSIM_SANITIZE)
add_test(NAME example.find_package_consumer
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${PROJECT_BINARY_DIR}
    -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer-check
    -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/check.cmake)
set_tests_properties(example.find_package_consumer PROPERTIES TIMEOUT 600)
endif()
