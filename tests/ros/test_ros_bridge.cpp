// The ROS adapters without a ROS master: conversions against their inverse and against our
// kinematics, the markers of a rendered scene, and a recorded bag read back with the rosbag API.
#include <cmath>
#include <filesystem>
#include <map>
#include <set>

#include <unistd.h>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "ara/core/data_dir.hpp"
#include "ara/core/error.hpp"
#include "ara/core/robot_facts.hpp"
#include "ara/kinematics/robot_model.hpp"
#include "ara/world/rgbd_camera.hpp"
#include "ara/world/world.hpp"
#include "ara_ros/bag_read.hpp"
#include "ara_ros/bag_record.hpp"
#include "ara_ros/convert.hpp"
#include "bag_summary.hpp"

using namespace ara;

namespace {

core::Cloud small_cloud(int w, int h) {
  core::Cloud c;
  c.width = w, c.height = h;
  for (int i = 0; i < w * h; ++i) c.points.emplace_back(0.01f * i, -0.02f * i, 0.5f + 0.001f * i);
  c.points[1] = Eigen::Vector3f::Constant(std::nanf(""));
  return c;
}

std::string tmp(const std::string& name) { return (std::filesystem::temp_directory_path() / ("ara_test_ros_" + std::to_string(::getpid()) + "_" + name)).string(); }

}  // namespace

TEST(RosConvert, CloudRoundTripKeepsOrganisationAndNaN) {
  for (const auto& [w, h] : {std::pair{4, 3}, std::pair{7, 1}}) {
    const core::Cloud c = small_cloud(w, h);
    std_msgs::Header hd;
    hd.frame_id = "camera_optical";
    const sensor_msgs::PointCloud2 m = ros_bridge::to_msg(c, hd);
    EXPECT_EQ(m.width, static_cast<unsigned>(w));
    EXPECT_EQ(m.height, static_cast<unsigned>(h));
    EXPECT_FALSE(m.is_dense);
    const core::Cloud back = ros_bridge::from_msg(m);
    ASSERT_EQ(back.size(), c.size());
    EXPECT_EQ(back.width, c.width);
    EXPECT_EQ(back.height, c.height);
    EXPECT_TRUE(std::isnan(back.points[1].x()));
    for (std::size_t i = 0; i < c.size(); ++i)
      if (i != 1) {
        EXPECT_EQ(back.points[i], c.points[i]) << i;
      }
  }
}

TEST(RosConvert, ReadsPaddedCloudsWithOtherFields) {
  // A camera driver's layout: x y z, 4 bytes of padding, rgb, 32 bytes a point.
  sensor_msgs::PointCloud2 m;
  m.width = 2, m.height = 1, m.point_step = 32, m.row_step = 64;
  for (const auto& [name, off] : {std::pair{"x", 0}, std::pair{"y", 4}, std::pair{"z", 8}, std::pair{"rgb", 16}}) {
    sensor_msgs::PointField f;
    f.name = name, f.offset = off, f.datatype = sensor_msgs::PointField::FLOAT32, f.count = 1;
    m.fields.push_back(f);
  }
  m.data.assign(64, 0);
  const float p[3] = {1.5f, -2.0f, 3.25f};
  std::memcpy(&m.data[32], p, 12);
  const core::Cloud c = ros_bridge::from_msg(m);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c.points[1], Eigen::Vector3f(1.5f, -2.0f, 3.25f));
}

TEST(RosConvert, RejectsMalformedClouds) {
  std_msgs::Header hd;
  sensor_msgs::PointCloud2 m = ros_bridge::to_msg(small_cloud(4, 3), hd);
  sensor_msgs::PointCloud2 short_data = m;
  short_data.data.resize(m.data.size() - 1);
  EXPECT_THROW(ros_bridge::from_msg(short_data), core::InputError);
  sensor_msgs::PointCloud2 no_z = m;
  no_z.fields.pop_back();
  EXPECT_THROW(ros_bridge::from_msg(no_z), core::InputError);
  sensor_msgs::PointCloud2 doubles = m;
  doubles.fields[0].datatype = sensor_msgs::PointField::FLOAT64;
  EXPECT_THROW(ros_bridge::from_msg(doubles), core::InputError);
  sensor_msgs::PointCloud2 beyond = m;
  beyond.fields[2].offset = 10;  // z would read past the 12-byte point
  EXPECT_THROW(ros_bridge::from_msg(beyond), core::InputError);
  sensor_msgs::PointCloud2 big = m;
  big.is_bigendian = true;
  EXPECT_THROW(ros_bridge::from_msg(big), core::InputError);
}

TEST(RosConvert, PosesRoundTripAndBadOnesAreRejected) {
  const Eigen::Isometry3d T = Eigen::Translation3d(0.1, -0.2, 0.3) * Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized());
  EXPECT_TRUE(ros_bridge::from_pose(ros_bridge::to_pose(T)).isApprox(T, 1e-12));
  geometry_msgs::Pose p = ros_bridge::to_pose(T);
  p.orientation.w = 0, p.orientation.x = 0, p.orientation.y = 0, p.orientation.z = 0;
  EXPECT_THROW(ros_bridge::from_pose(p), core::InputError);
  p = ros_bridge::to_pose(T);
  p.position.y = std::nan("");
  EXPECT_THROW(ros_bridge::from_pose(p), core::InputError);
}

TEST(RosConvert, UrdfTreeComposesToTheKinematicsChain) {
  // Truth: our kinematics' T_footA_footB(q). The tf tree from base_link through j1..j6 and the fixed
  // joints to foot_b must compose to it at any joint angles.
  const std::string urdf = core::data_path("models/ara.urdf");
  const ros_bridge::UrdfTree tree(urdf);
  const kinematics::RobotModel robot = kinematics::load_robot_model(urdf);
  EXPECT_EQ(tree.root(), "base_link");
  for (int trial = 0; trial < 5; ++trial) {
    kinematics::JointVector q;
    for (int i = 0; i < 6; ++i) q[i] = 0.3 * std::sin(1.7 * trial + i);
    std::map<std::string, std::pair<std::string, Eigen::Isometry3d>> parent;
    for (const auto& list : {tree.moving(q, ros_bridge::stamp(1)), tree.fixed(ros_bridge::stamp(1))})
      for (const auto& t : list) parent[t.child_frame_id] = {t.header.frame_id, ros_bridge::from_transform(t)};
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    for (std::string link = "foot_b"; link != "base_link";) {
      ASSERT_TRUE(parent.count(link)) << link << " is not connected to base_link";
      T = parent[link].second * T;
      link = parent[link].first;
    }
    const Eigen::Isometry3d truth = robot.a_to_b.forward(q);
    EXPECT_LT((T.translation() - truth.translation()).norm(), 1e-9);
    EXPECT_LT(Eigen::AngleAxisd(T.linear().transpose() * truth.linear()).angle(), 1e-9);
  }
  EXPECT_THROW(ros_bridge::UrdfTree("/nonexistent.urdf"), core::InputError);
}

TEST(RosConvert, TheUrdfsCameraIsRobotYamlsCameraMount) {
  // ara_perception takes the mount from tf (robot_state_publisher's, from the URDF) and ara from
  // robot.yaml: the two files must agree.
  const core::RobotFacts facts = core::load_robot_facts(core::data_path("config/robot.yaml"));
  bool found = false;
  for (const auto& t : ros_bridge::UrdfTree(core::data_path("models/ara.urdf")).fixed(ros_bridge::stamp(1)))
    if (t.child_frame_id == "camera_optical") {
      found = true;
      EXPECT_EQ(t.header.frame_id, "base_link");
      const Eigen::Isometry3d T = ros_bridge::from_transform(t);
      EXPECT_LT((T.translation() - facts.T_base_camera.translation()).norm(), 1e-9);
      EXPECT_LT(Eigen::AngleAxisd(T.linear().transpose() * facts.T_base_camera.linear()).angle(), 1e-6);
    }
  EXPECT_TRUE(found);
}

TEST(RosConvert, DecisionAndMarkersOfARenderedWall) {
  // The paper's experiment: on the floor slab 0.52 m before the wall, the decision is inch-worm with
  // its landing on the wall; the message and the markers say the same as the library.
  const core::RobotFacts facts = core::load_robot_facts(core::data_path("config/robot.yaml"));
  const world::World w = world::load_world(core::data_path("worlds/two_slabs.yaml"));
  const Eigen::Isometry3d T_world_base(Eigen::Translation3d(0.28, 0, 0));  // the view robot_wall
  const core::Cloud cloud = world::RgbdCamera(w, world::CameraModel{}).render(T_world_base * facts.T_base_camera, 1).cloud;
  perception::SwitchingParams params;
  params.set_footprint(facts.footprint_length, facts.footprint_width);
  perception::SwitchingPerception perception(params);
  const perception::Decision& d = perception.perceive(ros_bridge::from_msg(ros_bridge::to_msg(cloud, {})), facts.T_base_camera);
  ASSERT_EQ(d.status, perception::DecisionStatus::inchworm) << d.reason;
  std_msgs::Header h;
  h.frame_id = "base_link";
  const ara_msgs::Decision m = ros_bridge::to_msg(d, h);
  EXPECT_EQ(m.status, "inchworm");
  EXPECT_TRUE(m.has_target);
  EXPECT_TRUE(ros_bridge::from_pose(m.target).isApprox(d.target->pose, 1e-9));
  EXPECT_EQ(m.candidates.size(), d.candidates.size());
  EXPECT_NEAR(m.target.position.x, 0.8 - 0.28, 0.01);  // on the wall face, 0.52 m ahead of the base
  const visualization_msgs::MarkerArray mk = ros_bridge::decision_markers(perception, facts.T_base_camera, h, facts.footprint_length, facts.footprint_width);
  ASSERT_FALSE(mk.markers.empty());
  EXPECT_EQ(mk.markers.front().action, visualization_msgs::Marker::DELETEALL);
  std::map<std::string, int> per_ns;
  for (const auto& x : mk.markers) per_ns[x.ns] += 1;
  EXPECT_EQ(per_ns["planes"], static_cast<int>(perception.surfaces().size()));
  EXPECT_EQ(per_ns["footprints"], 1 + static_cast<int>(d.candidates.size()) + (d.paper.landing ? 1 : 0));
  EXPECT_EQ(per_ns["boundary"], 1);
  for (const auto& x : mk.markers)
    if (x.ns == "footprints" && x.id == 0) {  // the target's rectangle, 2 mm above the landing, in base_link
      ASSERT_EQ(x.points.size(), 5u);
      Eigen::Vector3d c = Eigen::Vector3d::Zero();
      for (int i = 0; i < 4; ++i) c += Eigen::Vector3d(x.points[i].x, x.points[i].y, x.points[i].z) / 4;
      EXPECT_LT((c - d.target->pose * Eigen::Vector3d(0, 0, 0.002)).norm(), 1e-6);
    }
}

TEST(RosBag, RecordsEveryTopicOfAMissionAndReadsItsCloudsBack) {
  const std::string path = tmp("record.bag");
  const core::RobotFacts facts = core::load_robot_facts(core::data_path("config/robot.yaml"));
  const world::World w = world::load_world(core::data_path("worlds/two_slabs.yaml"));
  const core::Cloud cloud = world::RgbdCamera(w, world::CameraModel{}).render(facts.T_base_camera, 1).cloud;
  {
    const auto rec = ros_bridge::record_mission(path, core::data_path("models/ara.urdf"), world::CameraModel{}.intrinsics);
    for (int i = 0; i < 10; ++i) {
      bench::MissionTick k;
      k.t = 0.02 * i;
      k.mode = i < 5 ? mission::Mode::localise : mission::Mode::mobile;
      k.T_world_a_estimate.translation() = Eigen::Vector3d(0.01 * i, 0, 0);
      k.T_world_a_true = k.T_world_a_estimate;
      rec->tick(k);
      if (i == 4) {
        hal::DepthFrame f;
        f.cloud = cloud;
        f.rgb = core::RgbImage(4, 3);
        f.stamp_s = k.t;
        rec->frame(f, k.T_world_a_estimate);
        rec->event({k.t, k.mode, "a frame"});
      }
    }
  }
  const BagSummary bag = summarise_bag(path);
  std::map<std::string, int> count = bag.count;
  for (const char* t : {"/tf", "/joint_states", "/odom", "/ground_truth/odom", "/ara/magnets/a", "/ara/magnets/b"}) EXPECT_EQ(count[t], 10) << t;
  EXPECT_EQ(count["/tf_static"], 1);
  EXPECT_EQ(count["/ara/mission/mode"], 2);  // localise, then mobile
  EXPECT_EQ(count["/ara/mission/events"], 1);
  for (const char* t : {"/camera/depth/points", "/camera/rgb/image_raw", "/camera/rgb/camera_info"}) EXPECT_EQ(count[t], 1) << t;
  EXPECT_EQ(count.count("/clock"), 0u);  // a bag has its own time
  // One tree: every frame but odom has a parent, and odom is the only root.
  for (const char* f : {"base_link", "link1", "link6", "end_effector", "foot_b", "camera_optical", "magnet_a", "magnet_b"}) EXPECT_TRUE(bag.children.count(f)) << f;
  EXPECT_EQ(bag.roots(), std::set<std::string>{"odom"});
  const auto clouds = ros_bridge::read_clouds(path, "/camera/depth/points");
  ASSERT_EQ(clouds.size(), 1u);
  EXPECT_EQ(clouds[0].frame_id, "camera_optical");
  ASSERT_EQ(clouds[0].cloud.size(), cloud.size());
  EXPECT_EQ(clouds[0].cloud.width, cloud.width);
  for (std::size_t i = 0; i < cloud.size(); i += 997)
    EXPECT_TRUE(clouds[0].cloud.points[i] == cloud.points[i] || (std::isnan(clouds[0].cloud.points[i].z()) && std::isnan(cloud.points[i].z())));
  try {
    ros_bridge::read_clouds(path, "/nope");
    ADD_FAILURE() << "an absent topic was read";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/camera/depth/points (sensor_msgs/PointCloud2)"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ros_bridge::read_clouds(path, "/odom"), core::InputError);
  EXPECT_THROW(ros_bridge::read_clouds(tmp("missing.bag"), "/x"), core::InputError);
  std::filesystem::remove(path);
}

TEST(RosConfig, RvizShowsTopicsThatTheNodesPublish) {
  // The saved RViz configuration (ros/rviz/ara.rviz) is YAML, is fixed in odom and names only
  // topics that ara_perception and ara_mission publish.
  const YAML::Node rviz = YAML::LoadFile(std::string(ARA_SOURCE_DIR) + "/ros/rviz/ara.rviz");
  const YAML::Node vm = rviz["Visualization Manager"];
  EXPECT_EQ(vm["Global Options"]["Fixed Frame"].as<std::string>(), "odom");
  const std::set<std::string> published = {"/camera/depth/points", "/camera/rgb/image_raw", "/ara/perception/markers", "/ara/decision/candidates",
                                           "/ara/decision/target", "/odom", "/ground_truth/odom"};
  int topics = 0;
  for (const auto& d : vm["Displays"])
    for (const char* key : {"Topic", "Marker Topic", "Image Topic"})
      if (d[key]) {
        EXPECT_TRUE(published.count(d[key].as<std::string>())) << d["Name"].as<std::string>() << ": " << d[key].as<std::string>();
        ++topics;
      }
  EXPECT_EQ(topics, static_cast<int>(published.size()));
}
