#pragma once
// Recording a mission into a bag, without ROS in the interface (the `ara` program is C++20; ROS 1's headers are not). Built
// with ARA_ROS (cmake/ara_ros.cmake).
#include <memory>
#include <string>

#include "ara/core/camera.hpp"
#include "mission_run.hpp"

namespace ara::ros_bridge {

/// A watcher that writes every topic of the mission (docs/ros.md) into `path`, the arm's links
/// included (no robot_state_publisher runs when a bag is recorded offline). The bag is closed when
/// the watcher is destroyed. Throws InputError when the file cannot be written or the URDF read.
std::unique_ptr<bench::MissionWatcher> record_mission(const std::string& path, const std::string& urdf_path,
                                                      const core::CameraIntrinsics& camera);

}  // namespace ara::ros_bridge
