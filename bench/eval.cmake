# The bootstrap's statistics on an evaluation-shaped pool (issue 10).
motionsim_add_benchmark(motionsim_eval_bench eval_bench.cpp)
target_link_libraries(motionsim_eval_bench PRIVATE TBB::tbb)
