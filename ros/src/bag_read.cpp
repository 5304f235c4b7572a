#include "ara_ros/bag_read.hpp"

#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/PointCloud2.h>

#include "ara/core/error.hpp"
#include "ara_ros/convert.hpp"

namespace ara::ros_bridge {

std::vector<StampedCloud> read_clouds(const std::string& path, const std::string& topic, std::size_t max_clouds) {
  rosbag::Bag bag;
  try {
    bag.open(path, rosbag::bagmode::Read);
  } catch (const rosbag::BagException& e) {
    throw core::InputError("bag " + path + ": cannot be read (" + e.what() + ")");
  }
  std::vector<StampedCloud> out;
  try {
    rosbag::View all(bag);
    std::string topics;
    bool found = false;
    for (const rosbag::ConnectionInfo* c : all.getConnections()) {
      topics += (topics.empty() ? "" : ", ") + c->topic + " (" + c->datatype + ")";
      if (c->topic == topic) {
        if (c->datatype != "sensor_msgs/PointCloud2")
          throw core::InputError("bag " + path + ": topic " + topic + " carries " + c->datatype + ", not sensor_msgs/PointCloud2");
        found = true;
      }
    }
    if (!found) throw core::InputError("bag " + path + ": no topic " + topic + " (it has " + (topics.empty() ? "none" : topics) + ")");
    rosbag::View view(bag, rosbag::TopicQuery(topic));
    for (const rosbag::MessageInstance& m : view) {
      const sensor_msgs::PointCloud2::ConstPtr msg = m.instantiate<sensor_msgs::PointCloud2>();
      if (!msg) throw core::InputError("bag " + path + ": a message on " + topic + " is not a PointCloud2");
      out.push_back({msg->header.stamp.toSec(), msg->header.frame_id, from_msg(*msg)});
      if (max_clouds > 0 && out.size() >= max_clouds) break;
    }
  } catch (const rosbag::BagException& e) {
    throw core::InputError("bag " + path + ": " + e.what());
  }
  return out;
}

}  // namespace ara::ros_bridge
