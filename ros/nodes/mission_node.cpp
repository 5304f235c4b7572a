// ara_mission: the autonomous mission (ara::mission's executive) on the simulated robot, as a node.
// The simulation drives ROS time (/clock, use_sim_time) and publishes what the robot's drivers
// would: /joint_states (robot_state_publisher turns them into the arm's /tf), odom -> base_link,
// /odom, the camera's cloud, image and camera_info, the magnet arrays, the mission's mode and
// events; ~bag also records all of it. The report goes to /ara/mission/report (latched, JSON).
#include <chrono>
#include <map>
#include <thread>

#include <ros/ros.h>

#include "ara/core/data_dir.hpp"
#include "ara/core/error.hpp"
#include "ara_ros/bag_record.hpp"
#include "ara_ros/mission_topics.hpp"
#include "ara_ros/node_common.hpp"

namespace {

using namespace ara;

class PublisherSink : public ros_bridge::Sink {
 public:
  explicit PublisherSink(ros::NodeHandle& nh) : nh_(nh) {}
  void put(const std::string& topic, const ros::Time&, const rosgraph_msgs::Clock& m) override { publish(topic, m); }
  void put(const std::string& topic, const ros::Time&, const tf2_msgs::TFMessage& m) override { publish(topic, m, topic == "/tf_static"); }
  void put(const std::string& topic, const ros::Time&, const sensor_msgs::JointState& m) override { publish(topic, m); }
  void put(const std::string& topic, const ros::Time&, const nav_msgs::Odometry& m) override { publish(topic, m); }
  void put(const std::string& topic, const ros::Time&, const ara_msgs::MagnetArray& m) override { publish(topic, m); }
  void put(const std::string& topic, const ros::Time&, const std_msgs::String& m) override { publish(topic, m, topic == "/ara/mission/mode"); }
  void put(const std::string& topic, const ros::Time&, const sensor_msgs::PointCloud2& m) override { publish(topic, m); }
  void put(const std::string& topic, const ros::Time&, const sensor_msgs::Image& m) override { publish(topic, m); }
  void put(const std::string& topic, const ros::Time&, const sensor_msgs::CameraInfo& m) override { publish(topic, m); }

 private:
  template <class M>
  void publish(const std::string& topic, const M& m, bool latch = false) {
    auto it = pubs_.find(topic);
    if (it == pubs_.end()) it = pubs_.emplace(topic, nh_.advertise<M>(topic, 20, latch)).first;
    it->second.publish(m);
  }
  ros::NodeHandle& nh_;
  std::map<std::string, ros::Publisher> pubs_;
};

/// The topics to the publishers and the bag, paced to `realtime` x wall time (0: as fast as it runs).
class NodeWatcher : public bench::MissionWatcher {
 public:
  NodeWatcher(ros_bridge::MissionTopics& topics, bench::MissionWatcher* bag, double realtime) : topics_(topics), bag_(bag), realtime_(realtime) {}
  void tick(const bench::MissionTick& k) override {
    if (bag_) bag_->tick(k);
    if (!ros::ok()) return;  // shutting down: the mission finishes unseen
    if (realtime_ > 0) std::this_thread::sleep_until(wall0_ + std::chrono::duration<double>(k.t / realtime_));
    topics_.tick(k);
  }
  void frame(const hal::DepthFrame& f, const Eigen::Isometry3d& T) override {
    if (bag_) bag_->frame(f, T);
    if (ros::ok()) topics_.frame(f, T);
  }
  void event(const mission::MissionEvent& e) override {
    if (bag_) bag_->event(e);
    if (ros::ok()) topics_.event(e);
  }

 private:
  ros_bridge::MissionTopics& topics_;
  bench::MissionWatcher* bag_;
  double realtime_;
  std::chrono::steady_clock::time_point wall0_ = std::chrono::steady_clock::now();
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "ara_mission");
  ros::NodeHandle nh, pnh("~");
  const ros_bridge::NodeConfig cfg = ros_bridge::node_config_or_exit(nh);
  bench::MissionRunOptions o = cfg.mission;
  o.seed = static_cast<std::uint64_t>(pnh.param("seed", 1));
  const double max_time = pnh.param("max_time", 0.0);
  if (max_time > 0) o.mission.max_sim_time_s = max_time;
  const std::string goal = pnh.param<std::string>("goal", "");
  if (!goal.empty()) o.goal = goal;
  o.out_dir = pnh.param<std::string>("out", "");
  const double realtime = pnh.param("realtime", 1.0);
  const std::string bag_path = pnh.param<std::string>("bag", "");

  try {
    const world::World w = world::load_world(core::find_data_file(pnh.param<std::string>("world", "worlds/two_slabs.yaml"), core::data_dirs()));
    const kinematics::RobotModel robot = kinematics::load_robot_model(cfg.urdf_path);
    const core::CameraIntrinsics camera = o.sim.camera ? o.sim.camera->intrinsics : world::CameraModel{}.intrinsics;
    PublisherSink sink(nh);
    ros_bridge::MissionTopicsOptions to;
    to.urdf_path = cfg.urdf_path;
    to.camera = camera;
    to.link_tf = pnh.param("link_tf", false);  // the launch file runs robot_state_publisher
    to.clock = true;
    ros_bridge::MissionTopics topics(sink, to);
    std::unique_ptr<bench::MissionWatcher> bag;
    if (!bag_path.empty()) bag = ros_bridge::record_mission(bag_path, cfg.urdf_path, camera);
    NodeWatcher watcher(topics, bag.get(), realtime);
    o.watcher = &watcher;
    ros::Publisher report_pub = nh.advertise<std_msgs::String>("/ara/mission/report", 1, true);
    ROS_INFO("ara_mission: starting (seed %llu%s)", static_cast<unsigned long long>(o.seed), bag_path.empty() ? "" : (", recording " + bag_path).c_str());
    const bench::MissionRun run = ros_bridge::run_mission_with_cnn(w, robot, cfg, o);
    bag.reset();  // closes the bag before anyone is told that the mission ended
    std_msgs::String report;
    report.data = run.report.dump();
    report_pub.publish(report);
    ROS_INFO("ara_mission: %s (%s), %d frames published", run.report["status"].get<std::string>().c_str(),
             run.report["reason"].get<std::string>().c_str(), topics.frames());
    if (pnh.param("exit_when_done", false)) {
      ros::WallDuration(0.5).sleep();  // wall: /clock stopped with the mission
      return 0;
    }
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL("ara_mission: %s", e.what());
    return 2;
  }
  return 0;
}
