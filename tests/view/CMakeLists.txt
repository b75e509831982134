motionsim_add_test(view
  viewer_data_test.cpp
  viewer_page_test.cpp
  html_text_test.cpp
  ../warp/warp_test_motions.cpp)
target_link_libraries(motionsim_view_tests PRIVATE nlohmann_json::nlohmann_json)
