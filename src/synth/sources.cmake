list(APPEND MOTIONSIM_SOURCES
  src/synth/human_skeleton.cpp
  src/synth/base_movements.cpp
  src/synth/movement.cpp
  src/synth/synthetic_take.cpp
  src/synth/synthetic_dataset_writer.cpp
  src/synth/synthetic_sequence.cpp)
