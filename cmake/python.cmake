# The Python package (python/), behind MOTIONSIM_BUILD_PYTHON = AUTO | ON | OFF.
#
# The interpreter: Python3_EXECUTABLE when given (`make python PYTHON=...`),
# else the active virtual environment's python3, else Debian's /usr/bin/python3
# (the Python that python3-numpy and python3-pybind11 belong to) when it
# exists, else whatever FindPython3 finds first. Another python3 earlier on
# PATH (pyenv, a self-built Python) is not picked by accident: the tests run
# under the interpreter printed here. AUTO builds the package when pybind11
# and that Python with NumPy are found, and says why not otherwise; under
# CI=true a missing piece is an error, as missing test data is.
if(MOTIONSIM_BUILD_PYTHON STREQUAL "OFF" OR MOTIONSIM_SANITIZE)
  if(MOTIONSIM_SANITIZE AND NOT MOTIONSIM_BUILD_PYTHON STREQUAL "OFF")
    message(STATUS "Python package: off in sanitizer builds (the interpreter is not instrumented)")
  endif()
  return()
endif()

if(NOT DEFINED Python3_EXECUTABLE)
  if(DEFINED ENV{VIRTUAL_ENV} AND EXISTS "$ENV{VIRTUAL_ENV}/bin/python3")
    set(Python3_EXECUTABLE "$ENV{VIRTUAL_ENV}/bin/python3")
  elseif(EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
endif()
find_package(Python3 3.9 COMPONENTS Interpreter Development.Module NumPy)
if(Python3_FOUND)
  find_package(pybind11 2.6 CONFIG)
endif()

set(missing)
if(NOT Python3_Interpreter_FOUND)
  list(APPEND missing "a Python 3 interpreter")
elseif(NOT Python3_Development.Module_FOUND)
  list(APPEND missing "the Python headers (python3-dev) for ${Python3_EXECUTABLE}")
elseif(NOT Python3_NumPy_FOUND)
  list(APPEND missing "NumPy (python3-numpy) for ${Python3_EXECUTABLE}")
elseif(NOT pybind11_FOUND)
  list(APPEND missing "pybind11 (pybind11-dev)")
endif()
if(missing)
  if(MOTIONSIM_BUILD_PYTHON STREQUAL "ON" OR "$ENV{CI}" STREQUAL "true")
    message(FATAL_ERROR "Python package: needs ${missing} (make deps installs them)")
  endif()
  message(STATUS "Python package: off, ${missing} not found (make deps installs it)")
  return()
endif()
message(STATUS "Python package: on, for ${Python3_EXECUTABLE} (Python ${Python3_VERSION}, "
               "NumPy ${Python3_NumPy_VERSION}, pybind11 ${pybind11_VERSION})")
add_subdirectory(python)
