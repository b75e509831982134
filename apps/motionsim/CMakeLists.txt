# What both executables share: parsing and error reporting (run_cli.cpp),
# the commands' common options and output, and the `serve` command's
# definition (commands/serve.cpp: motionsim parses it, motionsim-serve runs it).
add_library(motionsim_cli_common STATIC
  cli_common.cpp
  run_cli.cpp
  progress.cpp
  malloc_tuning.cpp
  commands/serve.cpp)
target_include_directories(motionsim_cli_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(motionsim_cli_common PUBLIC motionsim CLI11::CLI11 nlohmann_json::nlohmann_json
                                           TBB::tbb PRIVATE motionsim_warnings)

add_executable(motionsim_cli
  main.cpp
  serve_exec.cpp
  commands/info.cpp
  commands/export.cpp
  commands/compare.cpp
  commands/bench.cpp
  commands/align.cpp
  commands/synth.cpp
  commands/evaluate.cpp
  commands/view.cpp
  commands/index.cpp
  commands/index_evaluate.cpp
  commands/search.cpp
  commands/measure.cpp)
set_target_properties(motionsim_cli PROPERTIES OUTPUT_NAME motionsim RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(motionsim_cli PRIVATE motionsim_cli_common motionsim_warnings)

# `motionsim serve` runs this executable, found beside motionsim
# (serve_exec.cpp): only it links cpp-httplib and what that links (OpenSSL,
# brotli, zlib), which cost every other command about 7 ms to load.
add_executable(motionsim_serve
  serve_main.cpp
  serve/serve_options.cpp
  serve/server.cpp
  serve/stop_signals.cpp
  serve/connection_guard.cpp
  serve/work_gate.cpp
  serve/http_error.cpp
  serve/served_library.cpp
  serve/upload.cpp
  serve/search_request.cpp
  serve/clip_routes.cpp
  serve/search_routes.cpp
  serve/view_routes.cpp
  serve/page_routes.cpp)
set_target_properties(motionsim_serve PROPERTIES OUTPUT_NAME motionsim-serve RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(motionsim_serve PRIVATE motionsim_cli_common httplib::httplib motionsim_warnings)
# Whatever builds motionsim builds the server it runs.
add_dependencies(motionsim_cli motionsim_serve)

# The library page of `motionsim serve` (web/library/), compiled into the
# server executable as the viewer's files are into the library
# (cmake/web_assets.cmake): the server reads nothing from disk but its index.
set(MOTIONSIM_LIBRARY_PAGE
  web/library/index.html
  web/library/library.css
  web/library/api.js
  web/library/state.js
  web/library/clip_list.js
  web/library/search_form.js
  web/library/results.js
  web/library/preview.js
  web/library/main.js)
set(library_page_paths)
foreach(asset ${MOTIONSIM_LIBRARY_PAGE})
  if(NOT EXISTS ${PROJECT_SOURCE_DIR}/${asset})
    message(FATAL_ERROR "listed page file ${asset} does not exist")
  endif()
  list(APPEND library_page_paths ${PROJECT_SOURCE_DIR}/${asset})
endforeach()
set(library_page_source ${PROJECT_BINARY_DIR}/generated/library_page.cpp)
string(REPLACE ";" "|" library_page_arg "${library_page_paths}")
add_custom_command(
  OUTPUT ${library_page_source}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${PROJECT_BINARY_DIR}/generated
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${library_page_source} "-DINPUTS=${library_page_arg}"
          -DNAMESPACE=motionsim::cli::serve::page -DHEADER=serve/page_assets.h
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake
  DEPENDS ${library_page_paths} ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake
  COMMENT "Embedding the library page's web files"
  VERBATIM)
target_sources(motionsim_serve PRIVATE ${library_page_source})
