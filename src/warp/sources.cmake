list(APPEND MOTIONSIM_SOURCES
  src/warp/uniform_time_warp.cpp
  src/warp/dtw_band.cpp
  src/warp/dtw_kernel.cpp
  src/warp/dtw_cost.cpp
  src/warp/dtw_guide.cpp
  src/warp/dynamic_time_warp.cpp
  src/warp/apply_time_warp.cpp)
# The cost kernels and the DTW kernel's finiteness check are loops the
# compiler must vectorize (they are the whole cost of DTW). With errno
# semantics sqrt stays a scalar call, and with trapping math the branchless
# selects of fast_acos are turned back into branches. Neither errno nor
# floating-point traps are used anywhere, and neither flag changes any
# computed value.
set_source_files_properties(src/warp/dtw_cost.cpp src/warp/dtw_kernel.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math")
