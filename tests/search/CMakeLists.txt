motionsim_add_test(search clip_features_test.cpp motion_index_test.cpp index_writer_test.cpp index_build_test.cpp
                   index_hash_test.cpp search_test.cpp search_shards_test.cpp search_real_data_test.cpp
                   search_reranks_test.cpp retrieval_metrics_test.cpp search_cones_test.cpp
                   search_position_bounds_test.cpp
                   search_kernels_test.cpp thread_workspace_test.cpp band_geometries_test.cpp
                   float_cone_cache_test.cpp)
target_link_libraries(motionsim_search_tests PRIVATE TBB::tbb ${CMAKE_DL_LIBS})
