list(APPEND MOTIONSIM_SOURCES
  src/skeleton/forward_kinematics.cpp
  src/skeleton/joint_map.cpp
  src/skeleton/joint_names.cpp
  src/skeleton/joint_resolver.cpp
  src/skeleton/joint_topology.cpp
  src/skeleton/posed_frames.cpp)
