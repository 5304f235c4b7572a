# The paper's Fig. 1 executive over the hal (DESIGN.md: mission): never includes world or sim.
ara_module(mission
  SOURCES drawing.cpp executive.cpp views.cpp
  PUBLIC_DEPS ara::hal ara::perception ara::planning ara::control ara::localization ara::kinematics ara::core
  PRIVATE_DEPS ara::inspection fmt::fmt)
