list(APPEND MOTIONSIM_SOURCES
  src/rotation/euler.cpp
  src/rotation/parameterisation.cpp)
