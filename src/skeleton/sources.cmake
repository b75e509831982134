list(APPEND MOTIONSIM_SOURCES
  src/skeleton/forward_kinematics.cpp
  src/skeleton/joint_map.cpp)
