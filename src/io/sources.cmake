list(APPEND MOTIONSIM_SOURCES
  src/io/load.cpp
  src/io/bvh_placeholder.cpp
  src/io/fbx_placeholder.cpp)
