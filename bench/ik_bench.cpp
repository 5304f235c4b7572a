#include "ik_bench.hpp"

#include <algorithm>
#include <chrono>
#include <random>

#include "ara/core/error.hpp"
#include "ara/kinematics/ik.hpp"
#include "ara/kinematics/kdl_ik.hpp"
#include "ara/kinematics/robot_model.hpp"
#include "render_bench.hpp"

namespace ara::bench {
namespace {
using Clock = std::chrono::steady_clock;
using kinematics::JointVector;

struct Tally {
  std::vector<double> us;
  int ok = 0;
  nlohmann::json json() const {
    std::vector<double> s = us;
    std::sort(s.begin(), s.end());
    double sum = 0;
    for (double t : us) sum += t;
    return {{"success_rate", static_cast<double>(ok) / us.size()}, {"median_us", s[s.size() / 2]}, {"mean_us", sum / us.size()},
            {"solved", ok}, {"queries", us.size()}};
  }
};

bool solved(const kinematics::SerialChain& c, const JointVector& q, const Eigen::Isometry3d& target, double tol) {
  const kinematics::PoseError e = kinematics::pose_error(c.forward(q), target);
  return c.within_limits(q, 1e-9) && e.position < tol && e.rotation < tol;
}
}  // namespace

nlohmann::json bench_ik(const IkBenchOptions& o) {
  if (o.standing != "a" && o.standing != "b") throw core::InputError("bench ik: --standing must be a or b");
  const kinematics::RobotModel model = kinematics::load_robot_model(o.urdf);
  const kinematics::SerialChain& chain = o.standing == "a" ? model.a_to_b : model.b_to_a;
  kinematics::IkParams params;
  params.max_attempts = o.attempts;
  params.accept_tolerance = o.tolerance;
  const kinematics::IkSolver ours(chain, params);
  // KDL's tolerance is on the twist norm: 1e-6 keeps both position and rotation below 1e-5.
  const kinematics::KdlIk kdl(chain, 100, 1e-6);
  std::mt19937_64 rng(o.seed);
  const JointVector lo = chain.lower(), hi = chain.upper(), seed = chain.mid_range();
  Tally t_ours, t_kdl, t_kdl_restarts;
  const auto budget = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double, std::milli>(o.time_limit_ms));
  for (int i = 0; i < o.count; ++i) {
    JointVector q;
    for (int k = 0; k < kinematics::kDof; ++k) q[k] = std::uniform_real_distribution<double>(lo[k], hi[k])(rng);
    const Eigen::Isometry3d target = chain.forward(q);

    auto t0 = Clock::now();
    const kinematics::IkResult r = ours.solve(target, seed);
    auto t1 = Clock::now();
    t_ours.us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    t_ours.ok += r.status == kinematics::IkStatus::ok && solved(chain, r.q, target, o.tolerance);

    JointVector out;
    t0 = Clock::now();
    kdl.solve(target, seed, out);
    t1 = Clock::now();
    t_kdl.us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    t_kdl.ok += solved(chain, out, target, o.tolerance);

    // KDL with random restarts until solved or the budget is spent (what MoveIt users do by hand).
    t0 = Clock::now();
    std::mt19937_64 restart_rng(o.seed + i);
    JointVector start = seed;
    bool ok = false;
    while (true) {
      kdl.solve(target, start, out);
      if (solved(chain, out, target, o.tolerance)) {
        ok = true;
        break;
      }
      if (Clock::now() - t0 > budget) break;
      for (int k = 0; k < kinematics::kDof; ++k) start[k] = std::uniform_real_distribution<double>(lo[k], hi[k])(restart_rng);
    }
    t_kdl_restarts.us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
    t_kdl_restarts.ok += ok;
  }
  return {{"ours", t_ours.json()},
          {"kdl", t_kdl.json()},
          {"kdl_restarts", t_kdl_restarts.json()},
          {"count", o.count},
          {"seed", o.seed},
          {"standing", o.standing},
          {"attempts", o.attempts},
          {"time_limit_ms", o.time_limit_ms},
          {"tolerance", o.tolerance},
          {"cpu", cpu_model()}};
}

}  // namespace ara::bench
