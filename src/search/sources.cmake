list(APPEND MOTIONSIM_SOURCES
  src/search/clip_features.cpp)
