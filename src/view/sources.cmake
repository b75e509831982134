list(APPEND MOTIONSIM_SOURCES
  src/view/viewer_data.cpp
  src/view/viewer_page.cpp
  src/view/html_text.cpp)
