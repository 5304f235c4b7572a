ara_module(planning
  SOURCES jump_sequence.cpp collision.cpp jump_planner.cpp landing.cpp jump_executor.cpp
  PUBLIC_DEPS ara::core ara::kinematics
  PRIVATE_DEPS fmt::fmt fcl ${OMPL_LIBRARIES})
target_include_directories(ara_planning SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
