ara_module(kinematics
  SOURCES chain.cpp robot_model.cpp ik.cpp kdl_ik.cpp
  PUBLIC_DEPS ara::core
  PRIVATE_DEPS fmt::fmt PkgConfig::URDFDOM PkgConfig::KDL)
