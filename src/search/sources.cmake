list(APPEND MOTIONSIM_SOURCES
  src/search/clip_features.cpp
  src/search/index_build.cpp
  src/search/index_hash.cpp
  src/search/index_reader.cpp
  src/search/index_writer.cpp
  src/search/search_summaries.cpp)
