list(APPEND MOTIONSIM_SOURCES
  src/io/load.cpp
  src/io/bvh_reader.cpp
  src/io/bvh_writer.cpp
  src/io/fbx_validate.cpp
  src/io/fbx_ascii.cpp
  src/io/fbx_scene.cpp
  src/io/fbx_curve.cpp
  src/io/fbx_transform.cpp
  src/io/fbx_motion_builder.cpp
  src/io/fbx_reader.cpp)
