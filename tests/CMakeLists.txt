ara_test(core SOURCES core/test_polygon.cpp core/test_pose.cpp core/test_config.cpp core/test_cloud_io.cpp)
ara_test(world SOURCES world/test_world_file.cpp world/test_builders.cpp world/test_corrosion.cpp world/test_camera.cpp)
