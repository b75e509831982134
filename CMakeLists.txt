cmake_minimum_required(VERSION 3.20)
project(motionsim VERSION 0.1.0 DESCRIPTION "Alignment and similarity of human motions" LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(MOTIONSIM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(MOTIONSIM_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(MOTIONSIM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(MOTIONSIM_FUZZ "Build libFuzzer targets (needs clang)" OFF)
set(MOTIONSIM_BUILD_PYTHON AUTO CACHE STRING
    "Build the Python package (ON, OFF, or AUTO: when pybind11 and a Python 3 with NumPy are found)")
set_property(CACHE MOTIONSIM_BUILD_PYTHON PROPERTY STRINGS AUTO ON OFF)
message(STATUS "motionsim ${PROJECT_VERSION}: build type ${CMAKE_BUILD_TYPE}, tests ${MOTIONSIM_BUILD_TESTS}, "
               "benchmarks ${MOTIONSIM_BUILD_BENCHMARKS}, sanitize ${MOTIONSIM_SANITIZE}, fuzz ${MOTIONSIM_FUZZ}, "
               "python ${MOTIONSIM_BUILD_PYTHON}")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
include(GNUInstallDirs)  # before any target names an install directory

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(TBB REQUIRED)
find_package(ZLIB REQUIRED)
list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
find_package(httplib 0.11 REQUIRED)  # cmake/Findhttplib.cmake: Debian's libcpp-httplib-dev

add_library(motionsim_warnings INTERFACE)
target_compile_options(motionsim_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
  # GCC 12 reports false -Wrestrict positives inside libstdc++'s std::string
  # (GCC bug 105329, fixed in 13).
  $<$<AND:$<CXX_COMPILER_ID:GNU>,$<VERSION_LESS:$<CXX_COMPILER_VERSION>,13>>:-Wno-restrict>)
if(MOTIONSIM_SANITIZE)
  target_compile_options(motionsim_warnings INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                                                      -fno-sanitize-recover=undefined)
  target_link_options(motionsim_warnings INTERFACE -fsanitize=address,undefined)
endif()

include(cmake/sources.cmake)

add_library(motionsim ${MOTIONSIM_SOURCES})
add_library(motionsim::motionsim ALIAS motionsim)
# The version header (motionsim/version.h), generated from project(VERSION)
# into the build tree's include/ and installed beside the other headers.
configure_file(cmake/version.h.in ${PROJECT_BINARY_DIR}/include/motionsim/version.h @ONLY)
target_include_directories(motionsim
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_features(motionsim PUBLIC cxx_std_20)
target_link_libraries(motionsim
  PUBLIC Eigen3::Eigen
  PRIVATE ZLIB::ZLIB nlohmann_json::nlohmann_json TBB::tbb $<BUILD_INTERFACE:motionsim_warnings>)
# libdeflate (Debian libdeflate-dev) inflates the FBX reader's compressed
# arrays about twice as fast as zlib; without it the reader uses zlib.
find_path(MOTIONSIM_LIBDEFLATE_INCLUDE_DIR libdeflate.h)
find_library(MOTIONSIM_LIBDEFLATE_LIBRARY deflate)
if(MOTIONSIM_LIBDEFLATE_INCLUDE_DIR AND MOTIONSIM_LIBDEFLATE_LIBRARY)
  message(STATUS "motionsim: FBX arrays inflated with libdeflate (${MOTIONSIM_LIBDEFLATE_LIBRARY})")
  set_source_files_properties(src/io/fbx_scene.cpp PROPERTIES COMPILE_DEFINITIONS MOTIONSIM_HAVE_LIBDEFLATE=1)
  if(NOT MOTIONSIM_LIBDEFLATE_INCLUDE_DIR IN_LIST CMAKE_CXX_IMPLICIT_INCLUDE_DIRECTORIES)
    # (a -I of a system folder would break libstdc++'s #include_next)
    set_property(SOURCE src/io/fbx_scene.cpp APPEND PROPERTY INCLUDE_DIRECTORIES "${MOTIONSIM_LIBDEFLATE_INCLUDE_DIR}")
  endif()
  target_link_libraries(motionsim PRIVATE "${MOTIONSIM_LIBDEFLATE_LIBRARY}")
else()
  message(STATUS "motionsim: libdeflate not found, FBX arrays inflated with zlib")
endif()
set_target_properties(motionsim PROPERTIES POSITION_INDEPENDENT_CODE ON)
include(cmake/web_assets.cmake)  # the viewer page's files, compiled in

add_subdirectory(apps/motionsim)

if(MOTIONSIM_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
  add_subdirectory(examples)
endif()
if(MOTIONSIM_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
if(MOTIONSIM_FUZZ)
  add_subdirectory(fuzz)
endif()
include(cmake/python.cmake)

include(cmake/install.cmake)
