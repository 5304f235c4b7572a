ara_module(world
  SOURCES world.cpp builders.cpp marker.cpp corrosion.cpp rgbd_camera.cpp scenes.cpp
  PUBLIC_DEPS ara::core
  PRIVATE_DEPS embree fmt::fmt opencv_core opencv_aruco)
target_include_directories(ara_world SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
