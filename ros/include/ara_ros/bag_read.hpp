#pragma once
// Reading the clouds of a bag, without ROS in the interface (the `ara` program is C++20; ROS 1's headers are not). Built
// with ARA_ROS (cmake/ara_ros.cmake).
#include <cstddef>
#include <string>
#include <vector>

#include "ara/core/cloud.hpp"

namespace ara::ros_bridge {

struct StampedCloud {
  double stamp_s = 0;     // the message's header stamp
  std::string frame_id;
  core::Cloud cloud;
};

/// Every sensor_msgs/PointCloud2 on `topic` in the bag, in time order (at most `max_clouds`; 0: all).
/// Throws InputError when the bag cannot be read, or the topic is absent or not PointCloud2 (the
/// message lists the bag's topics and types).
std::vector<StampedCloud> read_clouds(const std::string& path, const std::string& topic, std::size_t max_clouds = 0);

}  // namespace ara::ros_bridge
