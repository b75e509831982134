list(APPEND MOTIONSIM_SOURCES
  src/core/error.cpp
  src/core/request_problem.cpp
  src/core/skeleton.cpp
  src/core/motion.cpp
  src/core/atomic_file.cpp
  src/core/motion_arrays.cpp
  src/core/motion_subset.cpp
  src/core/thread_limit.cpp)
