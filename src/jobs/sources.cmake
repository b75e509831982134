# The jobs: one request, validation, run and result document per front-end
# job (include/motionsim/jobs/), on top of the modules.
list(APPEND MOTIONSIM_SOURCES
  src/jobs/request.cpp
  src/jobs/number_text.cpp
  src/jobs/text_table.cpp
  src/jobs/search_job.cpp
  src/jobs/search_report.cpp
  src/jobs/retrieval_job.cpp
  src/jobs/retrieval_report.cpp
  src/jobs/index_jobs.cpp
  src/jobs/compare_job.cpp
  src/jobs/align_job.cpp
  src/jobs/view_job.cpp
  src/jobs/synth_job.cpp)
