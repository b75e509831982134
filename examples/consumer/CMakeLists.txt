cmake_minimum_required(VERSION 3.20)
project(motionsim_consumer LANGUAGES CXX)
find_package(motionsim 0.1 CONFIG REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE motionsim::motionsim)
# The package's version (motionsimConfigVersion.cmake), for main.cpp to
# compare with the installed motionsim/version.h.
target_compile_definitions(consumer PRIVATE PACKAGE_VERSION="${motionsim_VERSION}")
