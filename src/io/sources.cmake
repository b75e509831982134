list(APPEND MOTIONSIM_SOURCES
  src/io/load.cpp
  src/io/bvh_reader.cpp
  src/io/bvh_writer.cpp
  src/io/fbx_reader.cpp
  src/io/isolated_load.cpp
  src/io/fbx_model_facts.cpp
  src/io/fbx_validate.cpp)
