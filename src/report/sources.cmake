list(APPEND MOTIONSIM_SOURCES
  src/report/table1.cpp
  src/report/html_report.cpp
  src/report/axis_ticks.cpp
  src/report/claims_table.cpp
  src/report/viewer_pages.cpp)
