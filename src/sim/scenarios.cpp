#include "ara/sim/scenarios.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <numbers>

#include <fmt/format.h>

#include "ara/control/mobile.hpp"
#include "ara/core/error.hpp"
#include "ara/planning/jump_executor.hpp"
#include "ara/sim/scene.hpp"

namespace ara::sim {

const char* to_string(ScenarioStatus s) {
  switch (s) {
    case ScenarioStatus::held: return "held";
    case ScenarioStatus::fell: return "fell";
    case ScenarioStatus::completed: return "completed";
    case ScenarioStatus::failed: return "failed";
    case ScenarioStatus::faulted: return "faulted";
  }
  return "failed";
}

namespace {

using control::MagnetMode;
using control::MagnetStatus;
using hal::Foot;

double area_of(const world::Member& m) { return m.face.area(); }

// The largest member whose top face's normal makes `vertical` true (|n . z| < 0.1) or false (n . z > 0.95).
const world::Member& largest(const world::World& w, bool vertical) {
  const world::Member* best = nullptr;
  for (const auto& m : w.members) {
    const double nz = m.pose.linear().col(2).z();
    if ((vertical ? std::abs(nz) < 0.1 : nz > 0.95) && (!best || area_of(m) > area_of(*best))) best = &m;
  }
  if (!best) throw core::InputError(fmt::format("sim: the world has no {} member", vertical ? "vertical" : "horizontal"));
  return *best;
}

double angle_deg(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle() * 180.0 / std::numbers::pi;
}

hal::JointTrajectory to_hal(const planning::TimedTrajectory& t) { return {t.t, t.q}; }

kinematics::JointVector mobile_configuration(const kinematics::RobotModel& robot) { return planning::mobile_configuration(robot, {}); }

// Steps the simulation, records samples and events, renders camera frames when asked.
struct Runner {
  Simulation& sim;
  ScenarioResult& r;
  const ScenarioOptions& o;
  hal::Robot body;
  Eigen::Vector3d origin[2];
  double next_sample = 0.0, next_frame = 0.0;
  bool tracking = false;
  double tracking_sq = 0.0;
  long tracking_n = 0;

  Runner(Simulation& s, ScenarioResult& result, const ScenarioOptions& options) : sim(s), r(result), o(options), body(s.robot()) {
    rebase();
  }
  double potential0 = 0.0;
  void rebase() {
    for (int f = 0; f < 2; ++f) origin[f] = sim.foot(static_cast<Foot>(f)).T_world_foot.translation();
    r.max_displacement_mm[0] = r.max_displacement_mm[1] = 0.0;
    potential0 = sim.potential_energy_j();
  }
  void event(const std::string& what) { r.events.push_back({sim.time_s(), what}); }
  double tracking_error() const { return (sim.joint_reference() - sim.joint_angles_true()).cwiseAbs().maxCoeff(); }

  void tick() {
    sim.step();
    const double t = sim.time_s();
    const FootState a = sim.foot(Foot::a), b = sim.foot(Foot::b);
    const double da = (a.T_world_foot.translation() - origin[0]).norm() * 1e3, db = (b.T_world_foot.translation() - origin[1]).norm() * 1e3;
    r.max_displacement_mm[0] = std::max(r.max_displacement_mm[0], da);
    r.max_displacement_mm[1] = std::max(r.max_displacement_mm[1], db);
    r.peak_kinetic_j = std::max(r.peak_kinetic_j, sim.kinetic_energy_j());
    r.potential_gain_j = sim.potential_energy_j() - potential0;
    r.peak_contact_n = std::max({r.peak_contact_n, a.contact_normal_n, b.contact_normal_n});
    r.peak_torque_nm = r.peak_torque_nm.cwiseMax(sim.joint_torques().cwiseAbs());
    if (tracking) {
      const double e = tracking_error();
      r.tracking_max_rad = std::max(r.tracking_max_rad, e);
      tracking_sq += e * e;
      ++tracking_n;
      r.tracking_rms_rad = std::sqrt(tracking_sq / tracking_n);
    }
    if (t + 1e-9 >= next_sample) {
      next_sample += 1.0 / o.sample_rate_hz;
      const auto ga = sim.array_gaps(Foot::a), gb = sim.array_gaps(Foot::b);
      ScenarioSample s;
      s.t = t;
      s.displacement_a_mm = da;
      s.displacement_b_mm = db;
      s.gap_a_mm = 500.0 * (ga.first + ga.second);
      s.gap_b_mm = 500.0 * (gb.first + gb.second);
      s.adhesion_a_n = a.adhesion_n;
      s.adhesion_b_n = b.adhesion_n;
      s.status_a = static_cast<int>(body.magnets->read(Foot::a).status);
      s.status_b = static_cast<int>(body.magnets->read(Foot::b).status);
      s.kinetic_j = sim.kinetic_energy_j();
      s.tracking_error_rad = tracking_error();
      r.samples.push_back(s);
    }
    if (o.camera_rate_hz > 0 && body.camera && t + 1e-9 >= next_frame) {
      next_frame += 1.0 / o.camera_rate_hz;
      body.camera->capture();
      ++r.frames;
    }
  }
  // Runs `duration` s; false when the robot fell.
  bool run(double duration) {
    const double end = sim.time_s() + duration - 0.5 * sim.timestep_s();
    while (sim.time_s() < end && !sim.fall().fell) tick();
    return !sim.fall().fell;
  }
  // Runs until `done` or `timeout` s; false on timeout or a fall.
  bool until(const std::function<bool()>& done, double timeout) {
    const double end = sim.time_s() + timeout;
    while (!done()) {
      if (sim.fall().fell || sim.time_s() >= end) return false;
      tick();
    }
    return true;
  }
  bool magnet(Foot f, MagnetMode mode, double timeout = 3.0) {
    body.magnets->command(f, mode);
    event(fmt::format("{} magnets -> {}", hal::to_string(f), control::to_string(mode)));
    const MagnetStatus want = mode == MagnetMode::touched ? MagnetStatus::touched
                              : mode == MagnetMode::untouched ? MagnetStatus::untouched
                                                              : MagnetStatus::released;
    const bool ok = until([&] {
      const MagnetStatus s = body.magnets->read(f).status;
      return s == want || s == MagnetStatus::fault;
    }, timeout);
    const hal::MagnetReading m = body.magnets->read(f);
    if (m.status == MagnetStatus::fault) {
      r.status = ScenarioStatus::faulted;
      r.reason = fmt::format("{} magnets: {}", hal::to_string(f), control::to_string(m.fault));
      event(r.reason);
      return false;
    }
    if (!ok && !sim.fall().fell) {
      r.status = ScenarioStatus::failed;
      r.reason = fmt::format("{} magnets did not reach {} within {:.1f} s (status {})", hal::to_string(f), control::to_string(mode), timeout,
                             control::to_string(m.status));
      event(r.reason);
    }
    return ok;
  }
  bool follow(const std::string& name, const planning::TimedTrajectory& t) {
    event(fmt::format("arm follows {} ({:.2f} s)", name, t.t.empty() ? 0.0 : t.t.back()));
    body.arm->follow(to_hal(t));
    tracking = true;
    const bool ok = until([&] { return !body.arm->moving(); }, (t.t.empty() ? 0.0 : t.t.back()) + 3.0);
    tracking = false;
    if (!ok && !sim.fall().fell) {
      r.status = ScenarioStatus::failed;
      r.reason = fmt::format("the arm did not finish {} (tracking error {:.3f} rad)", name, tracking_error());
      event(r.reason);
    }
    return ok;
  }
};

void finish(ScenarioResult& r, const Simulation& sim, const std::chrono::steady_clock::time_point t0) {
  r.fall = sim.fall();
  if (r.fall.fell) {
    r.status = ScenarioStatus::fell;
    r.reason = fmt::format("fell at {:.3f} s: {}", r.fall.time_s, r.fall.cause);
  }
  r.mjcf = sim.mjcf();
  r.sim_time_s = sim.time_s();
  r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.realtime_factor = r.wall_time_s > 0 ? r.sim_time_s / r.wall_time_s : 0.0;
}

SimParams with_camera(const ScenarioOptions& o) {
  SimParams p = o.sim;
  if (o.camera_rate_hz > 0 && !p.camera) p.camera = world::CameraModel{};
  return p;
}

}  // namespace

const char* to_string(Scenario s) {
  switch (s) {
    case Scenario::park_wall: return "park-wall";
    case Scenario::cantilever: return "cantilever";
    case Scenario::drive: return "drive";
    case Scenario::jump: return "jump";
  }
  return "?";
}

Scenario scenario_from_string(const std::string& name) {
  for (Scenario s : {Scenario::park_wall, Scenario::cantilever, Scenario::drive, Scenario::jump})
    if (name == to_string(s)) return s;
  throw core::InputError(fmt::format("unknown scenario '{}' (park-wall, cantilever, drive, jump)", name));
}

Eigen::Isometry3d on_face(const world::Member& m, const Eigen::Vector2d& uv, const Eigen::Vector3d& x_hint) {
  const Eigen::Vector3d n = m.pose.linear().col(2);
  Eigen::Vector3d x = x_hint - x_hint.dot(n) * n;
  if (x.norm() < 1e-6) x = m.pose.linear().col(0);
  x.normalize();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() << x, n.cross(x), n;
  T.translation() = m.pose * Eigen::Vector3d(uv.x(), uv.y(), 0.0);
  return T;
}

ScenarioResult run_scenario(const world::World& world, const kinematics::RobotModel& robot, const core::RobotFacts& facts,
                            const ScenarioOptions& o) {
  if (!(o.sample_rate_hz > 0) || o.duration_s < 0 || !(o.drive_distance_m > 0) || !(o.drive_speed_m_s > 0) ||
      o.drive_speed_m_s > facts.wheels.max_speed)
    throw core::InputError(fmt::format("sim: bad scenario options (sample rate {}, duration {}, drive {} m at {} m/s, wheel limit {} m/s)",
                                       o.sample_rate_hz, o.duration_s, o.drive_distance_m, o.drive_speed_m_s, facts.wheels.max_speed));
  const auto t0 = std::chrono::steady_clock::now();
  ScenarioResult r;
  r.scenario = to_string(o.scenario);
  planning::JumpExecutionParams jp;
  jp.footprint_length = facts.footprint_length;
  jp.footprint_width = facts.footprint_width;
  const double settle = 1.0;

  if (o.scenario == Scenario::park_wall || o.scenario == Scenario::cantilever) {
    const world::Member& wall = largest(world, true);
    const Eigen::Vector2d centre = wall.face.bounds().center();
    const Eigen::Vector3d down(0, 0, -1);  // foot A's x: foot B (behind it) is above
    const bool park = o.scenario == Scenario::park_wall;
    InitialPose start;
    start.T_world_foot_a = on_face(wall, centre, down) * Eigen::Translation3d(park ? 0.15 : 0.0, 0, 0);
    start.q = park ? mobile_configuration(robot) : jp.convenient;
    Simulation sim(world, robot, facts, start, with_camera(o), o.seed, park ? MagnetMode::untouched : MagnetMode::touched,
                   park ? MagnetMode::untouched : MagnetMode::released);
    for (const Fault& f : o.faults) sim.inject(f);
    Runner run(sim, r, o);
    run.event(park ? "parked on the wall, both arrays untouched" : "cantilevered from foot A (touched), foot B released");
    if (run.run(settle)) {
      run.rebase();
      const double duration = o.duration_s > 0 ? o.duration_s : park ? 60.0 : 10.0;
      if (o.switch_at_s >= 0 && o.switch_at_s < duration) {
        run.run(o.switch_at_s);
        if (park) {
          run.body.magnets->command(Foot::a, MagnetMode::released);
          run.body.magnets->command(Foot::b, MagnetMode::released);
          run.event("both arrays commanded released");
        } else {
          run.body.magnets->command(Foot::a, MagnetMode::untouched);
          run.event("foot A's array commanded untouched");
        }
        run.run(duration - o.switch_at_s);
      } else {
        run.run(duration);
      }
    }
    r.status = ScenarioStatus::held;
    for (Foot f : {Foot::a, Foot::b})
      if (sim.robot().magnets->read(f).status == MagnetStatus::fault) {
        r.status = ScenarioStatus::faulted;
        r.reason = fmt::format("{} magnets: {}", hal::to_string(f), control::to_string(sim.robot().magnets->read(f).fault));
      }
    finish(r, sim, t0);
    return r;
  }

  if (o.scenario == Scenario::drive) {
    const world::Member& floor = largest(world, false);
    const Eigen::AlignedBox2d b = floor.face.bounds();
    const bool along_x = b.sizes().x() >= b.sizes().y();
    const int axis = along_x ? 0 : 1;
    const double behind = -jp.mobile.translation().x() + facts.footprint_length / 2 + 0.02;  // foot B's rear edge behind foot A
    const double ahead = facts.footprint_length / 2 + 0.02;
    Eigen::Vector2d uv = b.center();
    uv[axis] = b.min()[axis] + behind;
    const double room = b.max()[axis] - ahead - uv[axis];
    if (room <= 0.05) throw core::InputError(fmt::format("sim: member '{}' is too short to drive on", floor.name));
    const Eigen::Vector3d x_world = floor.pose.linear().col(axis);
    InitialPose start;
    start.T_world_foot_a = on_face(floor, uv, x_world);
    start.q = mobile_configuration(robot);
    Simulation sim(world, robot, facts, start, with_camera(o), o.seed);
    for (const Fault& f : o.faults) sim.inject(f);
    Runner run(sim, r, o);
    if (run.run(settle)) {
      run.rebase();
      const Eigen::Isometry3d T0 = sim.foot(Foot::a).T_world_foot;
      const hal::WheelTicks k0 = run.body.drive->ticks(Foot::a);
      r.commanded_m = std::min(o.drive_distance_m, room);
      run.event(fmt::format("driving {:.3f} m at {:.3f} m/s", r.commanded_m, o.drive_speed_m_s));
      // A trapezoid in time: 0.1 m/s^2 up and down, open loop (the wheels' servos hold the speed).
      const double v = o.drive_speed_m_s, accel = 0.1, ramp = v / accel;
      const double cruise = std::max(0.0, r.commanded_m / v - ramp);
      const double total = cruise + 2 * ramp;
      const double t_start = sim.time_s();
      const double per_wheel = 1.0 / facts.wheels.radius;
      while (sim.time_s() - t_start < total && !sim.fall().fell) {
        const double u = sim.time_s() - t_start;
        const double speed = u < ramp ? accel * u : u < ramp + cruise ? v : std::max(0.0, v - accel * (u - ramp - cruise));
        run.body.drive->command(Foot::a, speed * per_wheel, speed * per_wheel);
        run.body.drive->command(Foot::b, -speed * per_wheel, -speed * per_wheel);  // foot B faces backwards
        run.tick();
      }
      run.body.drive->command(Foot::a, 0, 0);
      run.body.drive->command(Foot::b, 0, 0);
      run.run(0.5);
      const hal::WheelTicks k1 = run.body.drive->ticks(Foot::a);
      const double per_tick = 2 * std::numbers::pi * facts.wheels.radius / facts.wheels.encoder_ticks;
      r.odometry_m = 0.5 * static_cast<double>((k1.left - k0.left) + (k1.right - k0.right)) * per_tick;
      const Eigen::Isometry3d T1 = sim.foot(Foot::a).T_world_foot;
      r.travelled_m = (T0.inverse() * T1).translation().x();
      r.odometry_error_mm = std::abs(r.odometry_m - r.travelled_m) * 1e3;
      run.event(fmt::format("travelled {:.4f} m, encoders say {:.4f} m", r.travelled_m, r.odometry_m));
    }
    r.status = ScenarioStatus::completed;
    finish(r, sim, t0);
    return r;
  }

  // The jump: plan it as the executor does (nominal outcomes), then execute it through the hal.
  const Eigen::Isometry3d T_world_a = o.standing ? *o.standing : Eigen::Isometry3d(Eigen::Translation3d(0.45, 0, 0));
  std::vector<Eigen::Isometry3d> targets = o.targets;
  if (targets.empty()) {
    const Eigen::Quaterniond q(0.5, -0.5, -0.5, 0.5);  // w x y z: ara plan-jump's demo targets on the wall slab
    targets = {Eigen::Translation3d(0.8, -0.25, 0.58) * q, Eigen::Translation3d(0.8, 0.15, 0.42) * q};
  }
  const std::string standing = standing_member(world, T_world_a);
  if (standing.empty()) throw core::InputError("sim: the jump's standing pose is not on any member's top face");
  std::vector<planning::LandingCandidate> candidates;
  for (std::size_t i = 0; i < targets.size(); ++i) {
    const std::string surface = standing_member(world, targets[i]);
    if (surface.empty()) throw core::InputError(fmt::format("sim: jump target {} is not on any member's top face", i));
    candidates.push_back({T_world_a.inverse() * targets[i], surface});
  }
  const planning::JumpExecution plan = planning::execute_jump(robot, environment_in(world, T_world_a), standing, candidates, jp, {}, o.seed);
  InitialPose start;
  start.T_world_foot_a = T_world_a;
  start.q = mobile_configuration(robot);
  Simulation sim(world, robot, facts, start, with_camera(o), o.seed);
  for (const Fault& f : o.faults) sim.inject(f);
  Runner run(sim, r, o);
  if (!plan) {
    r.status = ScenarioStatus::failed;
    r.reason = "the jump could not be planned: " + (plan.report.empty() ? plan.landing.reason : plan.report);
    finish(r, sim, t0);
    return r;
  }
  auto segment = [&](const std::string& name) -> const planning::TimedTrajectory& {
    for (const auto& s : plan.segments)
      if (s.name == name) return s.trajectory;
    throw core::InputError("sim: the jump's plan has no segment " + name);
  };
  run.event(fmt::format("planned: landing on candidate {} on '{}'", plan.landed, candidates[plan.landed].surface));
  bool ok = run.run(settle);
  run.rebase();
  const kinematics::JointVector q_land = segment("approach").q.back();
  r.min_standing_adhesion_n = 1e9;
  ok = ok && run.magnet(Foot::a, MagnetMode::touched) && run.magnet(Foot::b, MagnetMode::released);
  if (ok) {
    const Eigen::Isometry3d T_world_a_now = sim.foot(Foot::a).T_world_foot;
    ok = run.follow("to_convenient", segment("to_convenient")) && run.follow("to_target", segment("to_target")) &&
         run.follow("approach", segment("approach"));
    r.min_standing_adhesion_n = std::min(r.min_standing_adhesion_n, sim.foot(Foot::a).adhesion_n);
    ok = ok && run.magnet(Foot::b, MagnetMode::touched);
    if (ok) {
      const Eigen::Isometry3d planned = T_world_a_now * robot.a_to_b.forward(q_land);
      const Eigen::Isometry3d landed = sim.foot(Foot::b).T_world_foot;
      r.landing_error_mm = (landed.translation() - planned.translation()).norm() * 1e3;
      r.landing_error_deg = angle_deg(landed.linear(), planned.linear());
      run.event(fmt::format("foot B landed {:.2f} mm, {:.2f} deg from FK of the plan", r.landing_error_mm, r.landing_error_deg));
    }
    ok = ok && run.magnet(Foot::a, MagnetMode::released);
    if (ok) {
      const Eigen::Isometry3d T_world_b = sim.foot(Foot::b).T_world_foot;
      const planning::TimedTrajectory& follower = segment("follower");
      ok = run.follow("follower", follower) && run.magnet(Foot::a, MagnetMode::touched);
      if (ok) {
        const Eigen::Isometry3d planned = T_world_b * robot.b_to_a.forward(follower.q.back());
        const Eigen::Isometry3d placed = sim.foot(Foot::a).T_world_foot;
        r.follower_error_mm = (placed.translation() - planned.translation()).norm() * 1e3;
        r.follower_error_deg = angle_deg(placed.linear(), planned.linear());
        run.event(fmt::format("foot A followed to {:.2f} mm, {:.2f} deg from FK of the plan", r.follower_error_mm, r.follower_error_deg));
        ok = run.magnet(Foot::a, MagnetMode::untouched) && run.magnet(Foot::b, MagnetMode::untouched) && run.run(1.0);
      }
    }
  }
  if (ok) r.status = ScenarioStatus::completed;
  if (r.min_standing_adhesion_n > 1e8) r.min_standing_adhesion_n = 0;
  finish(r, sim, t0);
  return r;
}

}  // namespace ara::sim
