motionsim_add_test(search clip_features_test.cpp search_test.cpp)
