// ara plan-jump: execute one inch-worm jump in a world (simulated outcomes all nominal): choose the
// landing among the targets, plan it, follow it with the other foot; print the phases, both
// trajectories and the statistics.
#include <fmt/format.h>

#include "ara/core/error.hpp"
#include "ara/core/pose.hpp"
#include "ara/core/robot_facts.hpp"
#include "ara/planning/jump_executor.hpp"
#include "ara/world/world.hpp"
#include "cli.hpp"
#include "ara/sim/scene.hpp"
#include "jump_viz.hpp"

namespace ara::app {

namespace {
nlohmann::json samples(const planning::TimedTrajectory& tr, double t0) {
  nlohmann::json out = nlohmann::json::array();
  for (std::size_t i = 0; i < tr.t.size(); ++i) out.push_back({{"t", t0 + tr.t[i]}, {"q", std::vector<double>(tr.q[i].data(), tr.q[i].data() + 6)}});
  return out;
}
}  // namespace

void add_plan_jump_verb(CLI::App& app, Output& out, std::function<void()>& run) {
  struct Args {
    std::string world, viz;
    DataFile urdf{kRobotModel}, robot{kRobotFacts};
    std::vector<double> standing, targets;
    std::uint64_t seed = 1;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("plan-jump", "execute an inch-worm jump of foot B (foot A standing) in a world: landing choice, plan, follower");
  cmd->add_option("--world", a->world, "world file (YAML)")->required();
  add_pose_option(*cmd, "--standing-foot-pose", a->standing, "pose of the standing foot's sole in the world")->required();
  add_pose_option(*cmd, "--target", a->targets,
                  "a candidate landing pose of foot B in the world (z = the surface's outward normal); repeat it for several, in preference order")
      ->required()
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  add_data_option(*cmd, "--urdf", a->urdf, "robot model");
  add_data_option(*cmd, "--robot", a->robot, "robot facts: the foot's footprint");
  cmd->add_option("--seed", a->seed, "planner seed")->capture_default_str();
  cmd->add_option("--viz", a->viz, "draw the jump (PNG)");
  cmd->callback([a, &out, &run] {
    run = [a, &out] {
      if (a->targets.empty() || a->targets.size() % 7 != 0)
        throw core::InputError(fmt::format("plan-jump: --target takes 7 numbers each (X Y Z QX QY QZ QW), got {} in all", a->targets.size()));
      const world::World w = world::load_world(a->world);
      const Eigen::Isometry3d T_world_base = core::pose_from_7(a->standing);
      const kinematics::RobotModel robot = kinematics::load_robot_model(a->urdf.path());
      const core::RobotFacts facts = core::load_robot_facts(a->robot.path());
      planning::JumpExecutionParams jump_params = config().planning;
      jump_params.footprint_length = facts.footprint_length;
      jump_params.footprint_width = facts.footprint_width;
      const Eigen::Isometry3d T_base_world = T_world_base.inverse();
      const std::vector<planning::Mesh> env = sim::environment_in(w, T_world_base);
      const std::string standing_surface = sim::standing_member(w, T_world_base);
      if (standing_surface.empty()) throw core::InputError("plan-jump: the standing foot's pose is not on any member's top face");
      std::vector<planning::LandingCandidate> candidates;
      for (std::size_t i = 0; i < a->targets.size() / 7; ++i) {
        const Eigen::Isometry3d T_world_target = core::pose_from_7(std::span<const double>(a->targets).subspan(7 * i, 7));
        const planning::LandingCandidate c{T_base_world * T_world_target, sim::standing_member(w, T_world_target)};
        if (c.surface.empty()) throw core::InputError(fmt::format("plan-jump: target {} is not on any member's top face", i));
        candidates.push_back(c);
      }
      const planning::JumpExecution ex = planning::execute_jump(robot, env, standing_surface, candidates, jump_params, {}, a->seed);
      const bool ok = static_cast<bool>(ex);

      nlohmann::json phases = nlohmann::json::array({planning::to_string(planning::JumpPhase::mobile)});
      nlohmann::json log = nlohmann::json::array();
      for (const auto& r : ex.log) {
        phases.push_back(planning::to_string(r.to));
        log.push_back({{"from", planning::to_string(r.from)}, {"event", planning::to_string(r.event)}, {"to", planning::to_string(r.to)},
                       {"standing_magnet", planning::to_string(r.standing)}, {"landing_magnet", planning::to_string(r.landing)},
                       {"same_surface", r.same_surface}, {"retries", r.retries}, {"note", r.note}});
      }
      nlohmann::json landing = nlohmann::json::array();
      for (std::size_t i = 0; i < ex.landing.outcomes.size(); ++i) {
        const auto& o = ex.landing.outcomes[i];
        landing.push_back({{"index", i}, {"surface", candidates[i].surface}, {"status", planning::to_string(o.status)}, {"reason", o.reason}, {"ms", o.ms}});
      }
      // The landing foot's trajectory (to the stand-off, then the approach) and the follower's, each from t = 0.
      nlohmann::json landing_traj = nlohmann::json::array(), follower_traj = nlohmann::json::array(), segments = nlohmann::json::array();
      double t_landing = 0;
      for (const auto& s : ex.segments) {
        const double duration = s.trajectory.t.empty() ? 0.0 : s.trajectory.t.back();
        segments.push_back({{"name", s.name}, {"base", s.base == planning::BaseFoot::a ? "foot_a" : "foot_b"}, {"duration_s", duration},
                            {"samples", s.trajectory.t.size()}});
        if (s.name == "to_target") landing_traj = nlohmann::json::array(), t_landing = 0;
        if (s.name == "to_target" || s.name == "approach") {
          for (auto& x : samples(s.trajectory, t_landing)) landing_traj.push_back(x);
          t_landing += duration;
        }
        if (s.name == "follower") follower_traj = samples(s.trajectory, 0);
      }
      const planning::JumpPlan& plan = ex.landing.plan;
      const std::string reason = !ex.report.empty() ? ex.report : ex.state.report;
      const nlohmann::json result = {
          {"status", planning::to_string(ex.status)},
          {"landing_status", planning::to_string(ex.landing.status)},
          {"reason", reason},
          {"final_phase", planning::to_string(ex.state.phase)},
          {"phases", phases},
          {"log", log},
          {"standing_surface", standing_surface},
          {"landed", ex.landed},
          {"landing_surface", ex.landed >= 0 ? candidates[ex.landed].surface : ""},
          {"landing", landing},
          {"follower_target", ex.landed >= 0 ? pose_json(ex.follower_target) : std::vector<double>{}},
          {"segments", segments},
          {"stats", {{"planning_ms", plan.planning_ms}, {"landing_choice_ms", ex.landing.total_ms}, {"goal_candidates", plan.goal_candidates},
                     {"waypoints", plan.waypoints.size()}, {"length_rad", plan.length_rad}, {"dense_valid", plan.dense_valid},
                     {"duration_s", t_landing}}},
          {"trajectory", landing_traj},
          {"follower_trajectory", follower_traj}};
      if (!a->viz.empty()) draw_jump(a->viz, w, T_world_base, robot, ex, candidates, {facts.footprint_length, facts.footprint_width});
      out.emit(result, ok ? fmt::format("jumped ({} -> {}, candidate {}): {} phases, landing {:.2f} rad in {:.1f} s, planned in {:.1f} ms; "
                                        "follower {:.1f} s",
                                        standing_surface, candidates[ex.landed].surface, ex.landed, ex.log.size(), plan.length_rad, t_landing,
                                        plan.planning_ms, follower_traj.empty() ? 0.0 : follower_traj.back()["t"].get<double>())
                          : "no jump: " + reason);
    };
  });
}

}  // namespace ara::app
