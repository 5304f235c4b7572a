#include "jump_bench.hpp"

#include <algorithm>
#include <map>
#include <numbers>
#include <random>

#include "ara/kinematics/ik.hpp"
#include "ara/planning/jump_planner.hpp"
#include "ara/sim/scene.hpp"
#include "ara/world/builders.hpp"
#include "render_bench.hpp"

namespace ara::bench {
namespace {
using kinematics::JointVector;

struct Query {
  std::string type;
  std::vector<world::Member> scene;  // "floor" (standing) and "target"
  Eigen::Isometry3d target;
};

// A target pose and its scene of the given type, in the standing foot's frame.
Query make_query(const std::string& type, std::mt19937_64& rng) {
  auto u = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
  Query q;
  q.type = type;
  const double side = u(0, 1) < 0.5 ? -1 : 1;
  if (type == "floor_to_wall" || type == "wall_to_floor") {
    // A wall facing the robot (normal -x); the landing foot's length along the wall at a random angle.
    const double xw = type == "floor_to_wall" ? u(0.25, 0.45) : u(0.3, 0.5);
    const double z = type == "floor_to_wall" ? u(0.38, 0.47) : u(0.3, 0.45);
    const Eigen::Matrix3d R = (Eigen::AngleAxisd(-std::numbers::pi / 2, Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(u(-std::numbers::pi, std::numbers::pi), Eigen::Vector3d::UnitZ())).toRotationMatrix();
    q.target = Eigen::Translation3d(xw, side * u(0.05, 0.22), z) * Eigen::Isometry3d(R);
    q.scene.push_back(world::plate("floor", Eigen::Isometry3d::Identity(), 0.5, 0.5, 0.012));
    q.scene.push_back(world::plate("target", Eigen::Translation3d(xw, 0, 0.4) * Eigen::AngleAxisd(-std::numbers::pi / 2, Eigen::Vector3d::UnitY()),
                                   0.8, 1.2, 0.012));
  } else {
    const double z = type == "floor_to_lower" ? -0.07 : 0.0;
    const double r = u(0.3, 0.55), a = u(-0.6, 0.6);
    q.target = Eigen::Translation3d(r * std::cos(a), r * std::sin(a), z) * Eigen::AngleAxisd(u(-std::numbers::pi, std::numbers::pi), Eigen::Vector3d::UnitZ());
    q.scene.push_back(world::plate("floor", Eigen::Isometry3d::Identity(), 0.4, 0.4, 0.012));  // ends 0.2 m out: a gap before the target
    q.scene.push_back(world::plate("target", q.target, 0.36, 0.32, 0.01));  // the landing plate, centred on the target
  }
  return q;
}

struct Tally {
  int solved = 0, valid = 0, queries = 0;
  std::map<std::string, int> failures;
  std::vector<double> ms, length;
  nlohmann::json json() const {
    auto pct = [](std::vector<double> v, double p) {
      if (v.empty()) return -1.0;
      std::sort(v.begin(), v.end());
      return v[std::min(v.size() - 1, static_cast<std::size_t>(p * (v.size() - 1) + 0.5))];
    };
    return {{"success_rate", queries ? static_cast<double>(solved) / queries : 0.0},
            {"valid_rate", solved ? static_cast<double>(valid) / solved : 0.0},
            {"median_ms", pct(ms, 0.5)},
            {"p95_ms", pct(ms, 0.95)},
            {"path_length_rad", pct(length, 0.5)},
            {"solved", solved},
            {"queries", queries},
            {"failures", failures}};
  }
};
}  // namespace

nlohmann::json bench_jump(const JumpBenchOptions& o) {
  const kinematics::RobotModel robot = kinematics::load_robot_model(o.urdf);
  std::mt19937_64 rng(o.seed);
  const char* types[] = {"floor_to_wall", "floor_to_lower", "across_gap", "wall_to_floor"};
  const planning::JumpPlanner planners[] = {planning::JumpPlanner::ours, planning::JumpPlanner::plain, planning::JumpPlanner::plain_simplify_max};
  std::map<planning::JumpPlanner, Tally> tally;
  nlohmann::json per_type = nlohmann::json::object();
  kinematics::IkParams ikp;
  const kinematics::IkSolver ik(robot.a_to_b, ikp);
  int made = 0, attempts = 0;
  while (made < o.count && attempts < 100 * o.count) {
    ++attempts;
    const Query q = make_query(types[made % 4], rng);
    std::vector<planning::Mesh> env;
    for (const auto& m : q.scene) env.push_back(sim::mesh_of(m));
    const planning::CollisionChecker checker(robot, env);
    planning::ContactAllowance allow{"floor", "target"};
    // Feasible: the landing pose and the stand-off 2 cm above it have IK solutions, the landing
    // one collision-free (the approach between them is the planner's to find).
    const auto sols = ik.solve_all(q.target, robot.a_to_b.mid_range(), 300, 50).solutions;
    bool feasible = false;
    for (const auto& s : sols) feasible = feasible || !checker.check(s, allow).collision;
    feasible = feasible && ik.solve(q.target * Eigen::Translation3d(0, 0, planning::JumpPlanParams{}.standoff), robot.a_to_b.mid_range()).status ==
                               kinematics::IkStatus::ok;
    // P_conv: foot B lifted above the floor in front of the robot (a fixed arm pose, checked).
    JointVector conv;
    conv << -0.9, 0.0, -0.6, 0.5, 0.0, 0.0;
    planning::ContactAllowance standing_only{"floor", ""};
    if (!feasible || checker.check(conv, standing_only).collision) continue;
    ++made;
    for (const planning::JumpPlanner planner : planners) {
      planning::JumpPlanParams p;
      p.planner = planner;
      const planning::JumpPlan plan = planning::plan_jump(robot, checker, conv, q.target, allow, p, o.seed + made);
      Tally& t = tally[planner];
      ++t.queries;
      if (!plan) {
        ++t.failures[q.type + ": " + plan.reason];
        continue;
      }
      ++t.solved;
      // The dense re-check at 0.005 rad, for both.
      planning::ContactAllowance in_air{"floor", ""};
      std::vector<JointVector> flight(plan.waypoints.begin(), plan.waypoints.end() - 10);
      t.valid += planning::dense_check(checker, flight, in_air, 0.005) ? 1 : 0;
      t.ms.push_back(plan.planning_ms);
      t.length.push_back(plan.length_rad);
    }
  }
  nlohmann::json out = {{"queries", made}, {"seed", o.seed}, {"cpu", cpu_model()}};
  for (const planning::JumpPlanner planner : planners) out[planning::to_string(planner)] = tally[planner].json();
  return out;
}

}  // namespace ara::bench
