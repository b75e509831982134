# The Python package `motionsim`: the extension motionsim._core (one binding
# file per library module, linked to the static library) and the package's
# Python files, assembled in ${PROJECT_BINARY_DIR}/python/motionsim so that
# PYTHONPATH=${PROJECT_BINARY_DIR}/python imports the build tree's copy.
# `make python` installs it (python/install.py); the tests use the build tree.
set(MOTIONSIM_PYTHON_DIR ${PROJECT_BINARY_DIR}/python)
set(MOTIONSIM_PYTHON_PACKAGE_DIR ${MOTIONSIM_PYTHON_DIR}/motionsim)

# NO_EXTRAS: no link-time optimisation or stripping, so the library code is
# compiled exactly as for the C++ programs (and links faster).
pybind11_add_module(motionsim_python MODULE NO_EXTRAS
  src/module.cpp
  src/convert.cpp
  src/core.cpp
  src/io.cpp
  src/skeleton.cpp
  src/correlation.cpp
  src/metrics.cpp
  src/warp.cpp
  src/eval.cpp
  src/report.cpp
  src/synth.cpp
  src/search.cpp
  src/retrieval.cpp)
set_target_properties(motionsim_python PROPERTIES
  OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${MOTIONSIM_PYTHON_PACKAGE_DIR})
target_link_libraries(motionsim_python PRIVATE motionsim TBB::tbb motionsim_warnings)

set(MOTIONSIM_PYTHON_FILES __init__.py _core.pyi py.typed
  distributed/__init__.py distributed/__main__.py distributed/_cli.py distributed/_clips.py
  distributed/_cluster.py distributed/_evaluate.py distributed/_pairwise.py distributed/_run.py
  distributed/_sources.py distributed/_errors.py distributed/_search.py distributed/_retrieval.py)
foreach(file ${MOTIONSIM_PYTHON_FILES})
  configure_file(motionsim/${file} ${MOTIONSIM_PYTHON_PACKAGE_DIR}/${file} COPYONLY)
endforeach()

if(MOTIONSIM_BUILD_TESTS)
  # One CTest entry per pytest file, label `python`; each runs the build
  # tree's package under the interpreter it was built for.
  set(MOTIONSIM_PYTHON_TEST_ENV
    "PYTHONPATH=${MOTIONSIM_PYTHON_DIR}"
    "PYTHONDONTWRITEBYTECODE=1"
    "MOTIONSIM_PYTHON_PACKAGE=${MOTIONSIM_PYTHON_PACKAGE_DIR}"
    "MOTIONSIM_PYTHON=${Python3_EXECUTABLE}"
    "MOTIONSIM_CLI=$<TARGET_FILE:motionsim_cli>"
    "MOTIONSIM_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  foreach(suite core io correlation compare pairwise warp eval synth errors threads stubs install search index retrieval version distributed distributed_faults)
    add_test(NAME python.${suite}
      COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
              ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_${suite}.py)
    set(labels python)
    if(suite MATCHES "^distributed")
      list(APPEND labels dask)  # motionsim.distributed on LocalClusters: ctest -L dask
    endif()
    set_tests_properties(python.${suite} PROPERTIES LABELS "${labels}" TIMEOUT 600
                         ENVIRONMENT "${MOTIONSIM_PYTHON_TEST_ENV}")
  endforeach()
  # The example, run as a test like the C++ examples.
  add_test(NAME example.python.align_and_score
    COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python/align_and_score.py
          --plot ${CMAKE_CURRENT_BINARY_DIR}/example_aligned_distance.png)
  set_tests_properties(example.python.align_and_score PROPERTIES LABELS python TIMEOUT 300
                       ENVIRONMENT "${MOTIONSIM_PYTHON_TEST_ENV}")
endif()
