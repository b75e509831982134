list(APPEND MOTIONSIM_SOURCES
  src/search/clip_features.cpp
  src/search/index_build.cpp
  src/search/index_hash.cpp
  src/search/index_contents.cpp
  src/search/index_open.cpp
  src/search/index_reader.cpp
  src/search/index_verify.cpp
  src/search/index_writer.cpp
  src/search/index_add.cpp
  src/search/index_commit.cpp
  src/search/search_library.cpp
  src/search/float_cone_cache.cpp
  src/search/search_summaries.cpp
  src/search/search_bounds.cpp
  src/search/search_cell_bounds.cpp
  src/search/search_cones.cpp
  src/search/search_position_bounds.cpp
  src/search/clip_search.cpp
  src/search/band_geometries.cpp
  src/search/clip_engine.cpp
  src/search/clip_stages.cpp
  src/search/prepared_query.cpp
  src/search/rerank.cpp
  src/search/search_reranks.cpp
  src/search/retrieval_metrics.cpp
  src/search/search_inputs.cpp
  src/search/clip_track.cpp
  src/search/subsequence_search.cpp
  src/search/search_shards.cpp)
# The bound kernels call fast_acos in loops (see src/warp/sources.cmake).
set_source_files_properties(src/search/search_bounds.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math")
# The portable position kernels' square roots, vectorized likewise.
set_source_files_properties(src/search/search_position_bounds.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math")
