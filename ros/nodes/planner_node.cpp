// ara_planner: the service /ara/plan_jump (ara_msgs/PlanJump): foot A's pose and foot B's candidate
// landings -> the landing choice, RRT-Connect and the follower against the world file ~world.
// `success` is true only when a landing was planned and checked; a failure says which step and why.
#include <ros/ros.h>
#include <trajectory_msgs/JointTrajectory.h>

#include "ara/core/data_dir.hpp"
#include "ara/core/error.hpp"
#include "ara/sim/scene.hpp"
#include "ara_msgs/PlanJump.h"
#include "ara_ros/convert.hpp"
#include "ara_ros/node_common.hpp"

namespace {

trajectory_msgs::JointTrajectory to_msg(const std::vector<std::string>& names, const std::vector<const ara::planning::TimedTrajectory*>& parts) {
  trajectory_msgs::JointTrajectory m;
  m.joint_names = names;
  double t0 = 0;
  for (const auto* tr : parts) {
    for (std::size_t i = 0; i < tr->t.size(); ++i) {
      trajectory_msgs::JointTrajectoryPoint p;
      p.positions.assign(tr->q[i].data(), tr->q[i].data() + 6);
      p.time_from_start = ros::Duration(t0 + tr->t[i]);
      m.points.push_back(p);
    }
    if (!tr->t.empty()) t0 += tr->t.back();
  }
  return m;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace ara;
  ros::init(argc, argv, "ara_planner");
  ros::NodeHandle nh, pnh("~");
  const ros_bridge::NodeConfig cfg = ros_bridge::node_config_or_exit(nh);
  world::World w;
  kinematics::RobotModel robot;
  try {
    w = world::load_world(core::find_data_file(ros_bridge::required_param(pnh, "world"), core::data_dirs()));
    robot = kinematics::load_robot_model(cfg.urdf_path);
  } catch (const std::exception& e) {
    ROS_FATAL("ara_planner: %s", e.what());
    return 2;
  }
  const std::vector<std::string> joints = {"j1", "j2", "j3", "j4", "j5", "j6"};
  const auto plan = [&](ara_msgs::PlanJump::Request& req, ara_msgs::PlanJump::Response& res) {
    res.success = false;
    res.landed = -1;
    res.status = planning::to_string(planning::JumpExecutionStatus::not_started);
    try {
      const Eigen::Isometry3d T_world_base = ros_bridge::from_pose(req.standing.pose);
      const std::string standing = sim::standing_member(w, T_world_base);
      if (standing.empty()) throw core::InputError("the standing foot's pose is not on any member's top face");
      const bool in_base = req.candidates.header.frame_id == "base_link";
      if (!in_base && !req.candidates.header.frame_id.empty() && req.candidates.header.frame_id != "world")
        throw core::InputError("candidates in frame '" + req.candidates.header.frame_id + "': give world or base_link");
      if (req.candidates.poses.empty()) throw core::InputError("no candidates");
      std::vector<planning::LandingCandidate> candidates;
      for (std::size_t i = 0; i < req.candidates.poses.size(); ++i) {
        const Eigen::Isometry3d T = ros_bridge::from_pose(req.candidates.poses[i]);
        const Eigen::Isometry3d T_world_target = in_base ? T_world_base * T : T;
        const std::string surface = sim::standing_member(w, T_world_target);
        if (surface.empty()) throw core::InputError("candidate " + std::to_string(i) + " is not on any member's top face");
        candidates.push_back({T_world_base.inverse() * T_world_target, surface});
      }
      const planning::JumpExecution ex =
          planning::execute_jump(robot, sim::environment_in(w, T_world_base), standing, candidates, cfg.planning, {}, req.seed);
      res.success = static_cast<bool>(ex);
      res.status = planning::to_string(ex.status);
      res.landing_status = planning::to_string(ex.landing.status);
      res.reason = !ex.report.empty() ? ex.report : ex.state.report;
      res.landed = ex.landed;
      res.planning_ms = ex.landing.plan.planning_ms;
      std::vector<const planning::TimedTrajectory*> landing, follower;
      for (const auto& s : ex.segments) {
        if (s.name == "to_target") landing.clear();
        if (s.name == "to_target" || s.name == "approach") landing.push_back(&s.trajectory);
        if (s.name == "follower") follower = {&s.trajectory};
      }
      res.trajectory = to_msg(joints, landing);
      res.follower_trajectory = to_msg(joints, follower);
    } catch (const core::InputError& e) {
      res.reason = e.what();
    }
    ROS_INFO("ara_planner: %s (%s)", res.success ? "planned" : "failed", res.reason.c_str());
    return true;  // the call was answered; `success` says whether a jump was planned
  };
  ros::ServiceServer srv = nh.advertiseService<ara_msgs::PlanJump::Request, ara_msgs::PlanJump::Response>("/ara/plan_jump", plan);
  ros::spin();
  return 0;
}
