ara_module(perception
  SOURCES preprocess.cpp planes.cpp paper_area.cpp footing.cpp switching.cpp plane_edges.cpp
  PUBLIC_DEPS ara::core
  PRIVATE_DEPS fmt::fmt opencv_core opencv_imgproc)
target_include_directories(ara_perception SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
