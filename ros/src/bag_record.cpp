#include "ara_ros/bag_record.hpp"

#include <rosbag/bag.h>

#include "ara/core/error.hpp"
#include "ara_ros/mission_topics.hpp"

namespace ara::ros_bridge {

namespace {

class BagSink : public Sink {
 public:
  explicit BagSink(const std::string& path) {
    try {
      bag_.open(path, rosbag::bagmode::Write);
      bag_.setCompression(rosbag::compression::LZ4);
    } catch (const rosbag::BagException& e) {
      throw core::InputError("bag " + path + ": cannot be written (" + e.what() + ")");
    }
  }
  ~BagSink() override { bag_.close(); }
  void put(const std::string& topic, const ros::Time& t, const rosgraph_msgs::Clock& m) override { bag_.write(topic, t, m); }
  void put(const std::string& topic, const ros::Time& t, const tf2_msgs::TFMessage& m) override { bag_.write(topic, t, m); }
  void put(const std::string& topic, const ros::Time& t, const sensor_msgs::JointState& m) override { bag_.write(topic, t, m); }
  void put(const std::string& topic, const ros::Time& t, const nav_msgs::Odometry& m) override { bag_.write(topic, t, m); }
  void put(const std::string& topic, const ros::Time& t, const ara_msgs::MagnetArray& m) override { bag_.write(topic, t, m); }
  void put(const std::string& topic, const ros::Time& t, const std_msgs::String& m) override { bag_.write(topic, t, m); }
  void put(const std::string& topic, const ros::Time& t, const sensor_msgs::PointCloud2& m) override { bag_.write(topic, t, m); }
  void put(const std::string& topic, const ros::Time& t, const sensor_msgs::Image& m) override { bag_.write(topic, t, m); }
  void put(const std::string& topic, const ros::Time& t, const sensor_msgs::CameraInfo& m) override { bag_.write(topic, t, m); }

 private:
  rosbag::Bag bag_;
};

class BagRecorder : public bench::MissionWatcher {
 public:
  BagRecorder(const std::string& path, const MissionTopicsOptions& o) : sink_(path), topics_(sink_, o) {}
  void tick(const bench::MissionTick& k) override { topics_.tick(k); }
  void frame(const hal::DepthFrame& f, const Eigen::Isometry3d& T) override { topics_.frame(f, T); }
  void event(const mission::MissionEvent& e) override { topics_.event(e); }

 private:
  BagSink sink_;
  MissionTopics topics_;
};

}  // namespace

std::unique_ptr<bench::MissionWatcher> record_mission(const std::string& path, const std::string& urdf_path, const core::CameraIntrinsics& camera) {
  MissionTopicsOptions o;
  o.urdf_path = urdf_path;
  o.camera = camera;
  o.link_tf = true;
  o.clock = false;
  return std::make_unique<BagRecorder>(path, o);
}

}  // namespace ara::ros_bridge
