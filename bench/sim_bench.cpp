#include "sim_bench.hpp"

#include <algorithm>
#include <vector>

#include "ara/core/robot_facts.hpp"
#include "ara/sim/scenarios.hpp"
#include "ara/world/builders.hpp"
#include "render_bench.hpp"

namespace ara::bench {

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

}  // namespace

nlohmann::json bench_sim(const SimBenchOptions& o) {
  const kinematics::RobotModel robot = kinematics::load_robot_model(o.urdf);
  const core::RobotFacts facts = core::load_robot_facts(o.robot_yaml);
  const world::World slabs = world::load_world(o.two_slabs);
  world::World floor;
  floor.members.push_back(world::plate("floor", Eigen::Isometry3d::Identity(), 2.0, 0.6, 0.012));
  struct Workload {
    std::string name;
    const world::World* world;
    sim::Scenario scenario;
    double duration;
  };
  const std::vector<Workload> workloads = {{"park-wall 10 s (two_slabs)", &slabs, sim::Scenario::park_wall, 10.0},
                                           {"drive 1 m (2 m floor)", &floor, sim::Scenario::drive, 0.0},
                                           {"jump (two_slabs, the paper's)", &slabs, sim::Scenario::jump, 0.0}};
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& w : workloads) {
    std::vector<double> physics, camera, sim_time;
    int frames = 0;
    std::string outcome;
    for (int k = 0; k < o.repeats; ++k)
      for (bool with_camera : {false, true}) {
        sim::ScenarioOptions so;
        so.scenario = w.scenario;
        so.duration_s = w.duration;
        so.seed = o.seed;
        so.camera_rate_hz = with_camera ? o.camera_rate_hz : 0.0;
        const sim::ScenarioResult r = sim::run_scenario(*w.world, robot, facts, so);
        (with_camera ? camera : physics).push_back(r.realtime_factor);
        if (with_camera) frames = r.frames;
        sim_time.push_back(r.sim_time_s);
        outcome = sim::to_string(r.status);
      }
    rows.push_back({{"name", w.name},
                    {"status", outcome},
                    {"sim_time_s", median(sim_time)},
                    {"physics_rtf", median(physics)},
                    {"camera_rtf", median(camera)},
                    {"frames", frames},
                    {"physics_rtf_runs", physics},
                    {"camera_rtf_runs", camera}});
  }
  const sim::SimParams p;
  return {{"workloads", rows},
          {"timestep_s", p.physics.timestep_s},
          {"camera_rate_hz", o.camera_rate_hz},
          {"repeats", o.repeats},
          {"threads", 1},
          {"cpu", cpu_model()}};
}

}  // namespace ara::bench
