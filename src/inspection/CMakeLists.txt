# libtorch (Debian's libtorch-dev, CPU) stays private: the public headers are torch-free.
ara_module(inspection
  SOURCES segnet.cpp model_header.cpp dataset.cpp metrics.cpp train.cpp defect_map.cpp
  PUBLIC_DEPS ara::core
  PRIVATE_DEPS fmt::fmt ${TORCH_LIBRARIES} opencv_core opencv_imgcodecs)
target_include_directories(ara_inspection SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS} ${TORCH_INCLUDE_DIRS})
