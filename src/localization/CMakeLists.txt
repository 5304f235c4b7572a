ara_module(localization
  SOURCES marker_localizer.cpp camera_calibration.cpp edge_matcher.cpp
  PUBLIC_DEPS ara::core
  PRIVATE_DEPS fmt::fmt opencv_core opencv_imgproc opencv_aruco opencv_calib3d)
target_include_directories(ara_localization SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
