// ara ik: joint vectors that put the moving foot at a pose in the standing foot's frame.
#include <cmath>

#include <fmt/format.h>

#include "ara/core/error.hpp"
#include "ara/core/pose.hpp"
#include "ara/kinematics/ik.hpp"
#include "ara/kinematics/robot_model.hpp"
#include "cli.hpp"

namespace ara::app {
namespace {
struct IkArgs {
  std::vector<double> target;
  std::string standing = "a";
  std::vector<double> seed;
  bool all = false;
  DataFile urdf{kRobotModel};
  int attempts = 0;         // 0: config kinematics.ik.max_attempts
  double timeout_ms = 0.0;  // 0: config kinematics.ik.timeout_ms
};

nlohmann::json solution_json(const kinematics::SerialChain& chain, const kinematics::JointVector& q,
                             const Eigen::Isometry3d& target) {
  const kinematics::PoseError e = kinematics::pose_error(chain.forward(q), target);
  return {{"q", std::vector<double>(q.data(), q.data() + kinematics::kDof)},
          {"position_error_m", e.position},
          {"rotation_error_rad", e.rotation}};
}
}  // namespace

void add_ik_verb(CLI::App& app, Output& out, std::function<void()>& run) {
  auto a = std::make_shared<IkArgs>();
  CLI::App* cmd = app.add_subcommand("ik", "inverse kinematics of the arm, from either standing foot");
  add_pose_option(*cmd, "--target", a->target, "pose of the moving foot in the standing foot's frame")->required();
  cmd->add_option("--standing", a->standing, "standing foot: a (move foot B) or b (move foot A)")->capture_default_str();
  cmd->add_option("--seed", a->seed, "seed joint vector j1..j6 (rad); default mid-range")->expected(6)->type_name("Q1 .. Q6");
  cmd->add_flag("--all", a->all, "all distinct solutions, nearest to the seed first");
  add_data_option(*cmd, "--urdf", a->urdf, "robot model");
  cmd->add_option("--attempts", a->attempts, "IK attempts per solve (x8 with --all): the search's bound (default: kinematics.ik.max_attempts)")
      ->check(CLI::Range(1, 100000000));
  cmd->add_option("--timeout-ms", a->timeout_ms, "safety net per solve: status timeout past it (default: kinematics.ik.timeout_ms)")
      ->check(CLI::PositiveNumber);
  cmd->callback([a, &out, &run] {
    run = [a, &out] {
      if (a->standing != "a" && a->standing != "b") throw core::InputError("ik: --standing must be a or b, got '" + a->standing + "'");
      const Eigen::Vector4d quat(a->target[3], a->target[4], a->target[5], a->target[6]);
      if (quat.allFinite() && std::abs(quat.norm() - 1.0) > 1e-6)
        throw core::InputError(fmt::format("ik: the target quaternion ({}, {}, {}, {}) has norm {:.9f}, not 1", quat[0], quat[1],
                                           quat[2], quat[3], quat.norm()));
      const Eigen::Isometry3d target = core::pose_from_7(a->target);  // rejects NaN
      const kinematics::RobotModel model = kinematics::load_robot_model(a->urdf.path());
      const kinematics::SerialChain& chain = a->standing == "a" ? model.a_to_b : model.b_to_a;
      kinematics::JointVector seed = chain.mid_range();
      if (!a->seed.empty()) seed = Eigen::Map<const kinematics::JointVector>(a->seed.data());
      kinematics::IkParams params = config().kinematics.ik;
      if (a->attempts > 0) params.max_attempts = a->attempts;
      if (a->timeout_ms > 0) params.timeout_ms = a->timeout_ms;
      const kinematics::IkSolver solver(chain, params);
      nlohmann::json solutions = nlohmann::json::array();
      std::string human;
      kinematics::IkResult r = solver.solve(target, seed);
      if (r.status == kinematics::IkStatus::ok) {
        std::vector<kinematics::JointVector> qs = {r.q};
        if (a->all) {
          const kinematics::IkSolutions all = solver.solve_all(target, seed, 8 * params.max_attempts);
          qs = all.solutions;
          if (all.status == kinematics::IkStatus::timeout) {
            r.status = all.status;
            r.reason = fmt::format("timeout: the {:.0f} ms safety net stopped the search for all solutions after {} attempts", params.timeout_ms,
                                   all.attempts);
          }
        }
        for (const auto& q : qs) {
          solutions.push_back(solution_json(chain, q, target));
          human += fmt::format("  q = [{:.6f}]\n", fmt::join(std::vector<double>(q.data(), q.data() + 6), ", "));
        }
      }
      nlohmann::json result = {{"status", kinematics::to_string(r.status)},
                               {"standing", a->standing},
                               {"solutions", solutions},
                               {"attempts", r.attempts}};
      if (r.status != kinematics::IkStatus::ok) {
        result["closest"] = solution_json(chain, r.q, target);
        result["closest"]["pose"] = pose_json(r.reached);
        result["reason"] = r.reason;
        human = fmt::format("  {}: {}\n", kinematics::to_string(r.status), r.reason);
      }
      out.emit(result, fmt::format("ik ({} standing): {} solution(s)\n{}", a->standing, solutions.size(), human));
    };
  });
}

void add_fk_verb(CLI::App& app, Output& out, std::function<void()>& run) {
  auto q = std::make_shared<std::vector<double>>();
  auto standing = std::make_shared<std::string>("a");
  auto urdf = std::make_shared<DataFile>(kRobotModel);
  CLI::App* cmd = app.add_subcommand("fk", "forward kinematics: the moving foot's pose in the standing foot's frame");
  cmd->add_option("--q", *q, "joint vector j1..j6 (rad)")->expected(6)->required()->type_name("Q1 .. Q6");
  cmd->add_option("--standing", *standing, "standing foot: a or b")->capture_default_str();
  add_data_option(*cmd, "--urdf", *urdf, "robot model");
  cmd->callback([q, standing, urdf, &out, &run] {
    run = [q, standing, urdf, &out] {
      if (*standing != "a" && *standing != "b") throw core::InputError("fk: --standing must be a or b, got '" + *standing + "'");
      const kinematics::JointVector v = Eigen::Map<const kinematics::JointVector>(q->data());
      if (!v.allFinite()) throw core::InputError("fk: the joint vector is not finite");
      const kinematics::RobotModel model = kinematics::load_robot_model(urdf->path());
      const kinematics::SerialChain& chain = *standing == "a" ? model.a_to_b : model.b_to_a;
      out.emit({{"pose", pose_json(chain.forward(v))}, {"within_limits", chain.within_limits(v)}},
               fmt::format("{}{}", core::format_pose(chain.forward(v)), chain.within_limits(v) ? "" : " (outside the joint limits)"));
    };
  });
}

}  // namespace ara::app
