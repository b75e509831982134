list(APPEND MOTIONSIM_SOURCES
  src/distance/angular_distance.cpp
  src/distance/position_distance.cpp
  src/distance/velocity_distance.cpp
  src/distance/point_cloud_distance.cpp)
