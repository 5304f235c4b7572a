#pragma once
// What the ROS tests check of a recorded bag, read with the rosbag API: messages per topic, and
// the tf tree's frames (every child and every parent on /tf and /tf_static).
#include <map>
#include <set>
#include <string>

#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <tf2_msgs/TFMessage.h>

struct BagSummary {
  std::map<std::string, int> count;
  std::set<std::string> children, parents;
  /// The frames that are a parent but no one's child: one tree has exactly one.
  std::set<std::string> roots() const {
    std::set<std::string> r;
    for (const auto& p : parents)
      if (!children.count(p)) r.insert(p);
    return r;
  }
};

inline BagSummary summarise_bag(const std::string& path) {
  rosbag::Bag bag(path, rosbag::bagmode::Read);
  BagSummary s;
  for (const rosbag::MessageInstance& m : rosbag::View(bag)) {
    ++s.count[m.getTopic()];
    if (auto tf = m.instantiate<tf2_msgs::TFMessage>())
      for (const auto& t : tf->transforms) s.children.insert(t.child_frame_id), s.parents.insert(t.header.frame_id);
  }
  return s;
}
