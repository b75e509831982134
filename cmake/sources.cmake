# The library's explicit source list, one block per module. Each module lists
# its own files in src/<module>/sources.cmake.
set(MOTIONSIM_SOURCES)
foreach(module core io skeleton rotation correlation distance metrics warp eval synth view report search jobs)
  include(${PROJECT_SOURCE_DIR}/src/${module}/sources.cmake OPTIONAL)
endforeach()
foreach(source ${MOTIONSIM_SOURCES})
  if(NOT EXISTS ${PROJECT_SOURCE_DIR}/${source})
    message(FATAL_ERROR "listed source ${source} does not exist")
  endif()
endforeach()
