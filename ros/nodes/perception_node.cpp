// ara_perception: sensor_msgs/PointCloud2 in (the camera's optical frame) -> the switching decision
// out (ara_msgs/Decision, the target as PoseStamped, the candidates as PoseArray, in base_link)
// and the paper's Fig. 11/12 as a MarkerArray. A thin wrapper over perception::SwitchingPerception.
// The camera's mount comes from tf (base_frame <- the cloud's frame, as a camera driver and
// robot_state_publisher give it), or with ~extrinsics:=robot_yaml from config/robot.yaml.
#include <geometry_msgs/PoseArray.h>
#include <geometry_msgs/PoseStamped.h>
#include <ros/ros.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include "ara/core/error.hpp"
#include "ara_ros/convert.hpp"
#include "ara_ros/node_common.hpp"

int main(int argc, char** argv) {
  using namespace ara;
  ros::init(argc, argv, "ara_perception");
  ros::NodeHandle nh, pnh("~");
  const ros_bridge::NodeConfig cfg = ros_bridge::node_config_or_exit(nh);
  const std::string base_frame = pnh.param<std::string>("base_frame", "base_link");
  const std::string extrinsics = pnh.param<std::string>("extrinsics", "tf");
  if (extrinsics != "tf" && extrinsics != "robot_yaml") {
    ROS_FATAL("ara_perception: ~extrinsics is '%s': give tf or robot_yaml", extrinsics.c_str());
    return 2;
  }
  tf2_ros::Buffer tf_buffer;
  tf2_ros::TransformListener tf_listener(tf_buffer);
  perception::SwitchingPerception perception(cfg.perception);

  ros::Publisher decision_pub = nh.advertise<ara_msgs::Decision>("/ara/decision", 5);
  ros::Publisher target_pub = nh.advertise<geometry_msgs::PoseStamped>("/ara/decision/target", 5);
  ros::Publisher candidates_pub = nh.advertise<geometry_msgs::PoseArray>("/ara/decision/candidates", 5);
  ros::Publisher markers_pub = nh.advertise<visualization_msgs::MarkerArray>("/ara/perception/markers", 5);
  const auto on_cloud = [&](const sensor_msgs::PointCloud2::ConstPtr& msg) {
    std_msgs::Header h;
    h.stamp = msg->header.stamp;
    h.frame_id = base_frame;
    h.seq = msg->header.seq;
    core::Cloud cloud;
    Eigen::Isometry3d T_base_camera = cfg.facts.T_base_camera;  // robot.yaml's camera_mount (the URDF's camera_optical)
    try {
      cloud = ros_bridge::from_msg(*msg);
      if (extrinsics == "tf") {
        std::string why;
        // No waiting: under /clock a timeout would never end once the clock stops. A cloud whose
        // frame tf does not know yet is answered invalid_message (a driver's next one will do).
        if (!tf_buffer.canTransform(base_frame, msg->header.frame_id, msg->header.stamp, &why))
          throw core::InputError("no transform " + base_frame + " <- '" + msg->header.frame_id + "' at the cloud's stamp: " + why);
        T_base_camera = ros_bridge::from_transform(tf_buffer.lookupTransform(base_frame, msg->header.frame_id, msg->header.stamp));
      }
    } catch (const core::InputError& e) {
      ROS_ERROR("ara_perception: %s", e.what());
      ara_msgs::Decision d;
      d.header = h;
      d.status = "invalid_message";
      d.mode = "none";
      d.reason = e.what();
      decision_pub.publish(d);
      return;
    }
    const perception::Decision& d = perception.perceive(cloud, T_base_camera);
    decision_pub.publish(ros_bridge::to_msg(d, h));
    geometry_msgs::PoseArray candidates;
    candidates.header = h;
    for (const auto& c : d.candidates) candidates.poses.push_back(ros_bridge::to_pose(c.pose));
    candidates_pub.publish(candidates);
    if (d.target) {
      geometry_msgs::PoseStamped target;
      target.header = h;
      target.pose = ros_bridge::to_pose(d.target->pose);
      target_pub.publish(target);
    }
    markers_pub.publish(ros_bridge::decision_markers(perception, T_base_camera, h, cfg.facts.footprint_length, cfg.facts.footprint_width));
    ROS_DEBUG("ara_perception: %s (%s), %.1f ms", perception::to_string(d.status), d.reason.c_str(), d.timing.total_ms);
  };
  ros::Subscriber sub = nh.subscribe<sensor_msgs::PointCloud2>(pnh.param<std::string>("cloud_topic", "/camera/depth/points"), 2, on_cloud);
  ros::spin();
  return 0;
}
