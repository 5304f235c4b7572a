ara_module(planning
  SOURCES jump_sequence.cpp collision.cpp
  PUBLIC_DEPS ara::core ara::kinematics
  PRIVATE_DEPS fmt::fmt fcl)
