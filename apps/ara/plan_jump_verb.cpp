// ara plan-jump: plan the landing foot's motion for one inch-worm jump in a world.
#include <fmt/format.h>

#include "ara/core/error.hpp"
#include "ara/core/pose.hpp"
#include "ara/planning/jump_planner.hpp"
#include "ara/planning/jump_sequence.hpp"
#include "ara/world/world.hpp"
#include "cli.hpp"
#include "jump_bench.hpp"

namespace ara::app {

void add_plan_jump_verb(CLI::App& app, Output& out, std::function<void()>& run) {
  struct Args {
    std::string world, urdf = "models/ara.urdf";
    std::vector<double> standing, target;
    std::uint64_t seed = 1;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("plan-jump", "plan an inch-worm jump of foot B (foot A standing) in a world");
  cmd->add_option("--world", a->world, "world file (YAML)")->required();
  add_pose_option(*cmd, "--standing-foot-pose", a->standing, "pose of the standing foot's sole in the world")->required();
  add_pose_option(*cmd, "--target", a->target, "landing pose of foot B in the world (z = the surface's outward normal)")->required();
  cmd->add_option("--urdf", a->urdf, "robot model")->capture_default_str();
  cmd->add_option("--seed", a->seed, "planner seed")->capture_default_str();
  cmd->callback([a, &out, &run] {
    run = [a, &out] {
      const world::World w = world::load_world(a->world);
      const Eigen::Isometry3d T_world_base = core::pose_from_7(a->standing), T_world_target = core::pose_from_7(a->target);
      const kinematics::RobotModel robot = kinematics::load_robot_model(a->urdf);
      std::vector<planning::Mesh> env;
      planning::ContactAllowance allow;
      const Eigen::Isometry3d T_base_world = T_world_base.inverse();
      for (const auto& m : w.members) {
        planning::Mesh mesh = bench::mesh_of(m);
        for (auto& v : mesh.vertices) v = T_base_world * v;
        env.push_back(std::move(mesh));
        if (world::on_top_face(m, T_world_base.translation(), 2e-3)) allow.standing_surface = m.name;
        if (world::on_top_face(m, T_world_target.translation(), 2e-3)) allow.landing_surface = m.name;
      }
      if (allow.standing_surface.empty()) throw core::InputError("plan-jump: the standing foot's pose is not on any member's top face");
      if (allow.landing_surface.empty()) throw core::InputError("plan-jump: the target is not on any member's top face");
      const planning::CollisionChecker checker(robot, env);
      kinematics::JointVector conv;  // P_conv: foot B lifted in front of the robot
      conv << -0.9, 0.0, -0.6, 0.5, 0.0, 0.0;
      const planning::JumpPlan plan = planning::plan_jump(robot, checker, conv, T_base_world * T_world_target, allow, {}, a->seed);
      nlohmann::json phases = nlohmann::json::array();
      for (int p = static_cast<int>(planning::JumpPhase::mobile); p <= static_cast<int>(planning::JumpPhase::to_mobile); ++p)
        if (p != static_cast<int>(planning::JumpPhase::retreating)) phases.push_back(planning::to_string(static_cast<planning::JumpPhase>(p)));
      nlohmann::json trajectory = nlohmann::json::array();
      for (std::size_t i = 0; i < plan.trajectory.t.size(); ++i) {
        const auto& q = plan.trajectory.q[i];
        trajectory.push_back({{"t", plan.trajectory.t[i]}, {"q", std::vector<double>(q.data(), q.data() + 6)}});
      }
      const nlohmann::json result = {{"status", plan.ok ? "ok" : "failed"},
                                     {"reason", plan.reason},
                                     {"phases", phases},
                                     {"standing_surface", allow.standing_surface},
                                     {"landing_surface", allow.landing_surface},
                                     {"stats", {{"planning_ms", plan.planning_ms}, {"goal_candidates", plan.goal_candidates},
                                                {"waypoints", plan.waypoints.size()}, {"length_rad", plan.length_rad},
                                                {"dense_valid", plan.dense_valid},
                                                {"duration_s", plan.trajectory.t.empty() ? 0.0 : plan.trajectory.t.back()}}},
                                     {"trajectory", trajectory}};
      out.emit(result, plan.ok ? fmt::format("jump planned: {} waypoints, {:.2f} rad, {:.1f} s of motion, {:.1f} ms to plan ({} -> {})",
                                             plan.waypoints.size(), plan.length_rad, plan.trajectory.t.back(), plan.planning_ms,
                                             allow.standing_surface, allow.landing_surface)
                               : "no jump: " + plan.reason);
    };
  });
}

}  // namespace ara::app
