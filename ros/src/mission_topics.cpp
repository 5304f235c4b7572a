#include "ara_ros/mission_topics.hpp"

#include "ara/control/magnet.hpp"

namespace ara::ros_bridge {

MissionTopics::MissionTopics(Sink& sink, const MissionTopicsOptions& options) : sink_(sink), options_(options), tree_(options.urdf_path) {}

namespace {

nav_msgs::Odometry odometry(const Eigen::Isometry3d& T, const Eigen::Isometry3d& T_prev, double dt, const ros::Time& t, const std::string& child) {
  nav_msgs::Odometry m;
  m.header.stamp = t;
  m.header.frame_id = "odom";
  m.child_frame_id = child;
  m.pose.pose = to_pose(T);
  if (dt > 0) {  // the twist in the child frame, from the last two poses
    const Eigen::Isometry3d d = T_prev.inverse() * T;
    const Eigen::AngleAxisd aa(d.linear());
    const Eigen::Vector3d v = d.translation() / dt, w = aa.axis() * aa.angle() / dt;
    m.twist.twist.linear.x = v.x(), m.twist.twist.linear.y = v.y(), m.twist.twist.linear.z = v.z();
    m.twist.twist.angular.x = w.x(), m.twist.twist.angular.y = w.y(), m.twist.twist.angular.z = w.z();
  }
  return m;
}

}  // namespace

void MissionTopics::tick(const bench::MissionTick& k) {
  const ros::Time t = stamp(k.t);
  last_t_ = k.t;
  if (options_.clock) {
    rosgraph_msgs::Clock c;
    c.clock = t;
    sink_.put("/clock", t, c);
  }
  if (!static_sent_) {
    tf2_msgs::TFMessage s;
    s.transforms = tree_.fixed(t);
    sink_.put("/tf_static", t, s);
    static_sent_ = true;
  }
  tf2_msgs::TFMessage tf;
  tf.transforms.push_back(to_transform(k.T_world_a_estimate, t, "odom", tree_.root()));
  if (options_.link_tf)
    for (auto& x : tree_.moving(k.q, t)) tf.transforms.push_back(x);
  sink_.put("/tf", t, tf);
  sink_.put("/joint_states", t, joint_state(tree_.arm_joints(), k.q, t));
  const double dt = have_previous_ ? k.t - previous_.t : 0.0;
  sink_.put("/odom", t, odometry(k.T_world_a_estimate, have_previous_ ? previous_.T_world_a_estimate : k.T_world_a_estimate, dt, t, tree_.root()));
  sink_.put("/ground_truth/odom", t, odometry(k.T_world_a_true, have_previous_ ? previous_.T_world_a_true : k.T_world_a_true, dt, t, tree_.root()));
  for (int f = 0; f < 2; ++f) {
    const hal::MagnetReading& r = k.magnets[f];
    ara_msgs::MagnetArray m;
    m.header.stamp = t;
    m.header.frame_id = f == 0 ? "magnet_a" : "magnet_b";
    m.foot = f == 0 ? "a" : "b";
    m.target = control::to_string(r.target);
    m.status = control::to_string(r.status);
    m.fault = control::to_string(r.fault);
    m.gap_left = r.gaps.gap_left_m;
    m.gap_right = r.gaps.gap_right_m;
    sink_.put(f == 0 ? "/ara/magnets/a" : "/ara/magnets/b", t, m);
  }
  const std::string mode = mission::to_string(k.mode);
  if (mode != last_mode_) {
    std_msgs::String s;
    s.data = mode;
    sink_.put("/ara/mission/mode", t, s);
    last_mode_ = mode;
  }
  previous_ = k;
  have_previous_ = true;
}

void MissionTopics::frame(const hal::DepthFrame& f, const Eigen::Isometry3d&) {
  const ros::Time t = stamp(f.stamp_s);
  std_msgs::Header h;
  h.stamp = t;
  h.frame_id = "camera_optical";
  h.seq = static_cast<std::uint32_t>(frames_);
  sink_.put("/camera/depth/points", t, to_msg(f.cloud, h));
  if (f.rgb.width > 0) sink_.put("/camera/rgb/image_raw", t, to_msg(f.rgb, h));
  sensor_msgs::CameraInfo info;
  info.header = h;
  const core::CameraIntrinsics& c = options_.camera;
  info.width = static_cast<std::uint32_t>(c.width), info.height = static_cast<std::uint32_t>(c.height);
  info.distortion_model = "plumb_bob";
  info.D = {0, 0, 0, 0, 0};
  info.K = {c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1};
  info.R = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  info.P = {c.fx, 0, c.cx, 0, 0, c.fy, c.cy, 0, 0, 0, 1, 0};
  sink_.put("/camera/rgb/camera_info", t, info);
  ++frames_;
}

void MissionTopics::event(const mission::MissionEvent& e) {
  std_msgs::String s;
  s.data = std::string(mission::to_string(e.mode)) + ": " + e.what;
  sink_.put("/ara/mission/events", stamp(e.t), s);
}

}  // namespace ara::ros_bridge
