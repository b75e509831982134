list(APPEND MOTIONSIM_SOURCES
  src/metrics/metric.cpp
  src/metrics/pair_scorer.cpp
  src/metrics/scoring_clip.cpp
  src/metrics/timing.cpp
  src/metrics/compare.cpp
  src/metrics/pairwise.cpp)
