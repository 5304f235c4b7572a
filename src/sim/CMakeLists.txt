# Everything simulated, behind the hal: the MuJoCo robot on steel (the only module that includes MuJoCo).
find_package(mujoco 2.2 REQUIRED)
ara_module(sim
  SOURCES fault.cpp mjcf.cpp simulation.cpp scene.cpp scenarios.cpp magnet_plant.cpp drive_plant.cpp
  PUBLIC_DEPS ara::hal ara::world ara::kinematics ara::control ara::planning ara::core
  PRIVATE_DEPS mujoco::mujoco fmt::fmt)
