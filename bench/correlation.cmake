# Correlation methods and rotation parameterisations (one 1,000-sample series;
# the 15 correlation metrics of two 1,000-frame, 8-joint clips).
motionsim_add_benchmark(motionsim_correlation_bench correlation_bench.cpp)
