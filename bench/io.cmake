motionsim_add_benchmark(motionsim_io_bench io_bench.cpp)
target_link_libraries(motionsim_io_bench PRIVATE TBB::tbb)
