add_executable(motionsim_cli
  main.cpp
  cli_common.cpp
  progress.cpp
  malloc_tuning.cpp
  commands/info.cpp
  commands/export.cpp
  commands/compare.cpp
  commands/bench.cpp
  commands/align.cpp
  commands/synth.cpp
  commands/evaluate.cpp
  commands/view.cpp
  commands/index.cpp
  commands/search.cpp
  commands/measure.cpp)
set_target_properties(motionsim_cli PROPERTIES OUTPUT_NAME motionsim RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_include_directories(motionsim_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(motionsim_cli PRIVATE motionsim CLI11::CLI11 nlohmann_json::nlohmann_json TBB::tbb
                                            motionsim_warnings)
