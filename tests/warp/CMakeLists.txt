motionsim_add_test(warp
  fast_acos_test.cpp
  dtw_kernel_test.cpp
  dtw_blocked_kernel_test.cpp
  dynamic_time_warp_test.cpp
  apply_time_warp_test.cpp
  uniform_time_warp_test.cpp
  warp_test_motions.cpp)
