list(APPEND MOTIONSIM_SOURCES
  src/rotation/euler.cpp
  src/rotation/parameterisation.cpp
  src/rotation/pose_track.cpp
  src/rotation/quaternion_mean.cpp)
