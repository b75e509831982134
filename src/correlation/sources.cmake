list(APPEND MOTIONSIM_SOURCES
  src/correlation/correlation.cpp)
