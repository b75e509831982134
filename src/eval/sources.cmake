list(APPEND MOTIONSIM_SOURCES
  src/eval/statistics.cpp
  src/eval/takes.cpp
  src/eval/labels.cpp
  src/eval/warnings.cpp
  src/eval/evaluate_request.cpp
  src/eval/pair_sets.cpp
  src/eval/bootstrap.cpp
  src/eval/map_walk.cpp
  src/eval/duplicates.cpp
  src/eval/evaluation.cpp
  src/eval/evaluation_steps.cpp
  src/eval/claims.cpp
  src/eval/variation.cpp)
