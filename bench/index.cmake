motionsim_add_benchmark(motionsim_index_bench index_bench.cpp)
target_link_libraries(motionsim_index_bench PRIVATE TBB::tbb)
# zlib (already present through Assimp) only to compare its crc32 with the
# index's checksum.
find_package(ZLIB QUIET)
if(ZLIB_FOUND)
  target_link_libraries(motionsim_index_bench PRIVATE ZLIB::ZLIB)
  target_compile_definitions(motionsim_index_bench PRIVATE MOTIONSIM_BENCH_HAS_ZLIB=1)
endif()
motionsim_add_benchmark(motionsim_index_search_bench index_search_bench.cpp)
motionsim_add_benchmark(motionsim_rerank_cost_bench rerank_cost_bench.cpp)
