// Against a real roscore with sim.launch running (tests/ros/test_ros_live.sh starts both): the
// perception node answers a rendered cloud with the library's decision and its markers, the planner
// service plans the paper's jump and refuses an impossible one, and the mission node publishes the
// robot's topics and records a bag whose topics, counts and tf tree are checked with the rosbag API.
#include <cstdlib>
#include <filesystem>
#include <map>
#include <set>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/String.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include "ara/core/data_dir.hpp"
#include "ara/core/robot_facts.hpp"
#include "ara/kinematics/robot_model.hpp"
#include "ara/world/rgbd_camera.hpp"
#include "ara/world/world.hpp"
#include "ara_msgs/Decision.h"
#include "ara_msgs/PlanJump.h"
#include "ara_ros/convert.hpp"
#include "bag_summary.hpp"

using namespace ara;

namespace {

std::string bag_path() {
  const char* p = std::getenv("ARA_TEST_BAG");
  return p ? p : "";
}

/// Spins until `done` or `timeout_s` of wall time.
template <class F>
bool spin_until(F done, double timeout_s) {
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(timeout_s);
  while (!done() && ros::WallTime::now() < end && ros::ok()) {
    ros::spinOnce();
    ros::WallDuration(0.01).sleep();
  }
  return done();
}

Eigen::Isometry3d standing() { return Eigen::Isometry3d(Eigen::Translation3d(0.45, 0, 0)); }

}  // namespace

TEST(RosLive, PerceptionNodeAnswersARenderedCloudAsTheLibraryDoes) {
  ros::NodeHandle nh;
  const core::RobotFacts facts = core::load_robot_facts(core::data_path("config/robot.yaml"));
  const world::World w = world::load_world(core::data_path("worlds/two_slabs.yaml"));
  const Eigen::Isometry3d T_world_base(Eigen::Translation3d(0.28, 0, 0));  // the view robot_wall: the wall's face 0.52 m ahead
  const core::Cloud cloud = world::RgbdCamera(w, world::CameraModel{}).render(T_world_base * facts.T_base_camera, 1).cloud;
  perception::SwitchingParams params;  // the shipped configuration's values are the defaults in code
  params.set_footprint(facts.footprint_length, facts.footprint_width);
  perception::SwitchingPerception perception(params);
  const perception::Decision expected = perception.perceive(cloud, facts.T_base_camera);
  ASSERT_EQ(expected.status, perception::DecisionStatus::inchworm);

  // Our frame is told apart from the mission's by its stamp (the mission's run from t = 0).
  const ros::Time mark(50000, 123);
  ara_msgs::Decision got;
  bool have = false, have_markers = false;
  ros::WallTime sent, received;
  visualization_msgs::MarkerArray markers;
  ros::Subscriber s1 = nh.subscribe<ara_msgs::Decision>("/ara/decision", 20, [&](const ara_msgs::Decision::ConstPtr& m) {
    // Until robot_state_publisher's /tf_static reaches the node, it cannot place the camera: again.
    if (m->header.stamp == mark && !have && m->status != "invalid_message") got = *m, have = true, received = ros::WallTime::now();
  });
  ros::Subscriber s2 = nh.subscribe<visualization_msgs::MarkerArray>("/ara/perception/markers", 20, [&](const visualization_msgs::MarkerArray::ConstPtr& m) {
    if (!m->markers.empty() && m->markers.front().header.stamp == mark && !have_markers) markers = *m, have_markers = true;
  });
  ros::Publisher pub = nh.advertise<sensor_msgs::PointCloud2>("/camera/depth/points", 1);
  ASSERT_TRUE(spin_until([&] { return pub.getNumSubscribers() > 0 && s1.getNumPublishers() > 0; }, 60)) << "no ara_perception node";
  std_msgs::Header h;
  h.stamp = mark;
  h.frame_id = "camera_optical";
  const sensor_msgs::PointCloud2 msg = ros_bridge::to_msg(cloud, h);
  ros::WallTime next = ros::WallTime::now();
  ASSERT_TRUE(spin_until([&] {
    if (!have && ros::WallTime::now() >= next) sent = ros::WallTime::now(), pub.publish(msg), next += ros::WallDuration(1.0);  // again, if the node's queue dropped it
    return have && have_markers;
  }, 60)) << "no decision for the published cloud";
  std::printf("[ measure  ] perception node: %.1f ms from publishing a %zu-point cloud to its decision; the node's perception took %.1f ms "
              "(beside the mission node at 2x real time)\n", 1e3 * (received - sent).toSec(), cloud.size(), got.total_ms);
  EXPECT_EQ(got.status, "inchworm");
  EXPECT_EQ(got.header.frame_id, "base_link");
  ASSERT_TRUE(got.has_target);
  EXPECT_TRUE(ros_bridge::from_pose(got.target).isApprox(expected.target->pose, 1e-6));
  EXPECT_EQ(got.candidates.size(), expected.candidates.size());
  std::set<std::string> ns;
  for (const auto& m : markers.markers) ns.insert(m.ns);
  for (const char* n : {"planes", "boundary", "footprints"}) EXPECT_TRUE(ns.count(n)) << n;

  // A cloud in a frame that tf does not know: no decision on a guessed mount, but the reason.
  ara_msgs::Decision refused;
  bool have_refused = false;
  const ros::Time mark2(50001, 7);
  ros::Subscriber s3 = nh.subscribe<ara_msgs::Decision>("/ara/decision", 20, [&](const ara_msgs::Decision::ConstPtr& m) {
    if (m->header.stamp == mark2) refused = *m, have_refused = true;
  });
  sensor_msgs::PointCloud2 lost = msg;
  lost.header.stamp = mark2;
  lost.header.frame_id = "nowhere";
  next = ros::WallTime::now();
  ASSERT_TRUE(spin_until([&] {
    if (!have_refused && ros::WallTime::now() >= next) pub.publish(lost), next += ros::WallDuration(2.0);
    return have_refused;
  }, 60)) << "no answer for a cloud in an unknown frame";
  EXPECT_EQ(refused.status, "invalid_message");
  EXPECT_EQ(refused.mode, "none");
  EXPECT_NE(refused.reason.find("nowhere"), std::string::npos) << refused.reason;
}

TEST(RosLive, PlannerServicePlansThePapersJumpAndRefusesAnImpossibleOne) {
  ros::NodeHandle nh;
  ASSERT_TRUE(ros::service::waitForService("/ara/plan_jump", ros::Duration(60))) << "no ara_planner node";
  ros::ServiceClient client = nh.serviceClient<ara_msgs::PlanJump>("/ara/plan_jump");
  ara_msgs::PlanJump srv;
  srv.request.standing.header.frame_id = "world";
  srv.request.standing.pose = ros_bridge::to_pose(standing());
  srv.request.candidates.header.frame_id = "world";
  // The wall slab's face (x = 0.8) 0.42 m up, z along its normal -x: scripts/demo.sh's target.
  geometry_msgs::Pose target;
  target.position.x = 0.8, target.position.y = 0.15, target.position.z = 0.42;
  target.orientation.x = -0.5, target.orientation.y = -0.5, target.orientation.z = 0.5, target.orientation.w = 0.5;
  srv.request.candidates.poses = {target};
  srv.request.seed = 1;
  ASSERT_TRUE(client.call(srv));
  EXPECT_TRUE(srv.response.success) << srv.response.status << ": " << srv.response.reason;
  EXPECT_EQ(srv.response.status, "jumped");
  EXPECT_EQ(srv.response.landed, 0);
  ASSERT_GT(srv.response.trajectory.points.size(), 2u);
  EXPECT_EQ(srv.response.trajectory.joint_names.size(), 6u);
  // Truth: the trajectory's last point puts foot B on the target (our kinematics, in the base frame).
  const kinematics::RobotModel robot = kinematics::load_robot_model(core::data_path("models/ara.urdf"));
  kinematics::JointVector q;
  for (int i = 0; i < 6; ++i) q[i] = srv.response.trajectory.points.back().positions[i];
  const Eigen::Vector3d landed = standing() * robot.a_to_b.forward(q).translation();
  EXPECT_LT((landed - Eigen::Vector3d(0.8, 0.15, 0.42)).norm(), 0.005) << landed.transpose();
  double t_prev = -1;
  for (const auto& p : srv.response.trajectory.points) EXPECT_GT(p.time_from_start.toSec(), t_prev), t_prev = p.time_from_start.toSec();
  EXPECT_GT(srv.response.follower_trajectory.points.size(), 1u);

  // Beyond reach on the floor (2 m ahead): an answered call that says it failed, and why.
  ara_msgs::PlanJump far = srv;
  far.request.candidates.poses[0] = ros_bridge::to_pose(Eigen::Isometry3d(Eigen::Translation3d(-0.3, 0.2, 0)));
  far.request.standing.pose = ros_bridge::to_pose(Eigen::Isometry3d(Eigen::Translation3d(0.7, 0, 0)));
  ASSERT_TRUE(client.call(far));
  EXPECT_FALSE(far.response.success);
  EXPECT_NE(far.response.status, "jumped");
  EXPECT_FALSE(far.response.reason.empty());
  EXPECT_TRUE(far.response.trajectory.points.empty());
  // Off the steel: refused with the reason.
  ara_msgs::PlanJump off = srv;
  off.request.candidates.poses[0].position.x = 3.0;
  ASSERT_TRUE(client.call(off));
  EXPECT_FALSE(off.response.success);
  EXPECT_NE(off.response.reason.find("not on any member"), std::string::npos) << off.response.reason;
}

/// The mission's live topics, listened to from the start (the mission may end before its test runs).
struct Listening {
  ros::NodeHandle nh;
  int joint_states = 0;
  std::string report;
  ros::Subscriber js = nh.subscribe<sensor_msgs::JointState>("/joint_states", 50, [this](const sensor_msgs::JointState::ConstPtr& m) {
    joint_states += m->name.size() == 6 ? 1 : 0;
  });
  ros::Subscriber rs = nh.subscribe<std_msgs::String>("/ara/mission/report", 1, [this](const std_msgs::String::ConstPtr& m) { report = m->data; });
  tf2_ros::Buffer buffer{ros::Duration(3600)};
  tf2_ros::TransformListener listener{buffer};
};
Listening* listening = nullptr;

TEST(RosLive, MissionNodePublishesTheRobotAndRecordsABag) {
  ASSERT_NE(listening, nullptr);
  const int& joint_states = listening->joint_states;
  const std::string& report = listening->report;
  // robot_state_publisher's links and the mission node's odom -> base_link make one tree, live.
  bool tree = false;
  ASSERT_TRUE(spin_until([&] {
    tree = tree || (listening->buffer.canTransform("odom", "foot_b", ros::Time(0)) && listening->buffer.canTransform("odom", "camera_optical", ros::Time(0)));
    return tree && joint_states > 5;
  }, 120)) << "joint states " << joint_states << ", tree " << tree;
  ASSERT_TRUE(spin_until([&] { return !report.empty(); }, 300)) << "the mission did not end";
  const nlohmann::json r = nlohmann::json::parse(report);
  EXPECT_FALSE(r["fell"].get<bool>());
  const double sim_time = r["sim_time_s"].get<double>();
  EXPECT_GT(sim_time, 1.0);

  ASSERT_FALSE(bag_path().empty());
  const BagSummary bag = summarise_bag(bag_path());
  std::map<std::string, int> count = bag.count;
  for (const char* t : {"/tf", "/tf_static", "/joint_states", "/odom", "/ground_truth/odom", "/ara/magnets/a", "/ara/magnets/b", "/ara/mission/mode",
                        "/ara/mission/events", "/camera/depth/points", "/camera/rgb/image_raw", "/camera/rgb/camera_info"})
    EXPECT_GT(count[t], 0) << t;
  // 50 Hz of robot time, from t = 0 to the end.
  EXPECT_NEAR(count["/joint_states"], 50 * sim_time, 3) << sim_time;
  EXPECT_EQ(count["/tf"], count["/joint_states"]);
  EXPECT_EQ(count["/camera/depth/points"], r["frames"].get<int>());
  for (const char* f : {"base_link", "link1", "link6", "foot_b", "camera_optical", "magnet_a", "magnet_b"}) EXPECT_TRUE(bag.children.count(f)) << f;
  EXPECT_EQ(bag.roots(), std::set<std::string>{"odom"});
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "ara_test_ros_live", ros::init_options::AnonymousName);
  Listening l;
  listening = &l;
  return RUN_ALL_TESTS();
}
