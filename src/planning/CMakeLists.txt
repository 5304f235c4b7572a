ara_module(planning
  SOURCES jump_sequence.cpp
  PUBLIC_DEPS ara::core)
