#pragma once
// A running mission as ROS topics: the one list of what the simulated robot publishes, for the
// mission node (to publishers) and for `ara mission --bag` (into a bag). Topics, frames and rates
// are in docs/ros.md.
#include <memory>
#include <string>

#include <nav_msgs/Odometry.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_msgs/String.h>
#include <tf2_msgs/TFMessage.h>

#include "ara/core/camera.hpp"
#include "ara_msgs/MagnetArray.h"
#include "ara_ros/convert.hpp"
#include "mission_run.hpp"

namespace ara::ros_bridge {

/// Where the messages go: one overload per message type (a bag writes each with its stamp, a node
/// publishes it).
class Sink {
 public:
  virtual ~Sink() = default;
  virtual void put(const std::string& topic, const ros::Time& t, const rosgraph_msgs::Clock& m) = 0;
  virtual void put(const std::string& topic, const ros::Time& t, const tf2_msgs::TFMessage& m) = 0;
  virtual void put(const std::string& topic, const ros::Time& t, const sensor_msgs::JointState& m) = 0;
  virtual void put(const std::string& topic, const ros::Time& t, const nav_msgs::Odometry& m) = 0;
  virtual void put(const std::string& topic, const ros::Time& t, const ara_msgs::MagnetArray& m) = 0;
  virtual void put(const std::string& topic, const ros::Time& t, const std_msgs::String& m) = 0;
  virtual void put(const std::string& topic, const ros::Time& t, const sensor_msgs::PointCloud2& m) = 0;
  virtual void put(const std::string& topic, const ros::Time& t, const sensor_msgs::Image& m) = 0;
  virtual void put(const std::string& topic, const ros::Time& t, const sensor_msgs::CameraInfo& m) = 0;
};

struct MissionTopicsOptions {
  std::string urdf_path;           // the robot's links for tf
  core::CameraIntrinsics camera;   // the depth camera's, for camera_info
  bool link_tf = true;             // publish the arm's links on /tf (false: robot_state_publisher does, from /joint_states)
  bool clock = false;              // publish /clock (a node driving ROS time; a bag has its own)
};

/// The mission's topics (docs/ros.md): /clock, /tf and /tf_static (odom -> base_link from the
/// executive's estimate, the URDF's links), /joint_states, /odom (the estimate), /ground_truth/odom
/// (the simulation's truth), /ara/magnets/{a,b}, /ara/mission/mode and /ara/mission/events,
/// /camera/depth/points, /camera/rgb/image_raw and /camera/rgb/camera_info for every frame taken.
class MissionTopics : public bench::MissionWatcher {
 public:
  MissionTopics(Sink& sink, const MissionTopicsOptions& options);
  void tick(const bench::MissionTick& tick) override;
  void frame(const hal::DepthFrame& frame, const Eigen::Isometry3d& T_world_a_estimate) override;
  void event(const mission::MissionEvent& event) override;
  int frames() const { return frames_; }
  double last_t() const { return last_t_; }

 private:
  Sink& sink_;
  MissionTopicsOptions options_;
  UrdfTree tree_;
  bool static_sent_ = false;
  std::string last_mode_;
  bench::MissionTick previous_;
  bool have_previous_ = false;
  int frames_ = 0;
  double last_t_ = 0;
};

}  // namespace ara::ros_bridge
