# The library's explicit source list, one block per module. Each module lists
# its own files in src/<module>/sources.cmake.
set(MOTIONSIM_SOURCES)
foreach(module core io skeleton rotation correlation distance metrics warp eval synth report)
  include(${PROJECT_SOURCE_DIR}/src/${module}/sources.cmake OPTIONAL)
endforeach()
# While modules are being written in parallel, tolerate listed files that do
# not exist yet (a warning, not a failure).
set(_existing)
foreach(source ${MOTIONSIM_SOURCES})
  if(EXISTS ${PROJECT_SOURCE_DIR}/${source})
    list(APPEND _existing ${source})
  else()
    message(WARNING "listed source ${source} does not exist (yet)")
  endif()
endforeach()
set(MOTIONSIM_SOURCES ${_existing})
