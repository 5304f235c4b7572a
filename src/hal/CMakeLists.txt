ara_module(hal
  SOURCES hal.cpp
  PUBLIC_DEPS ara::core ara::kinematics ara::control)
