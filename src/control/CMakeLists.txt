ara_module(control
  SOURCES pid.cpp path.cpp mobile.cpp coverage.cpp magnet.cpp
  PUBLIC_DEPS ara::core
  PRIVATE_DEPS fmt::fmt)
