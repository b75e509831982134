list(APPEND MOTIONSIM_SOURCES
  src/correlation/correlation.cpp
  src/correlation/inversions.cpp
  src/correlation/sort_order.cpp)
