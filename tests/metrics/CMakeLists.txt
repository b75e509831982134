motionsim_add_test(metrics metric_test.cpp pair_scorer_test.cpp scoring_clip_test.cpp timing_test.cpp compare_test.cpp pairwise_test.cpp)
