ara_module(control
  SOURCES pid.cpp path.cpp mobile.cpp coverage.cpp
  PUBLIC_DEPS ara::core
  PRIVATE_DEPS fmt::fmt)
