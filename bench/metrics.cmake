motionsim_add_benchmark(motionsim_metrics_bench metrics_bench.cpp)
# compare_motions on two clips named on the command line (bench/python_bench.py).
motionsim_add_benchmark(motionsim_compare_bench compare_bench.cpp)
