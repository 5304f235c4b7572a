#include "control_bench.hpp"

#include <algorithm>
#include <chrono>

#include "ara/control/magnet.hpp"
#include "ara/control/mobile.hpp"
#include "ara/sim/drive_plant.hpp"
#include "ara/sim/magnet_plant.hpp"

namespace ara::bench {

nlohmann::json bench_control(std::uint64_t seed) {
  nlohmann::json tracking = nlohmann::json::array();
  for (const char* name : {"straight", "arc", "s-curve", "lawnmower"})
    for (control::Tracker tr : {control::Tracker::mixed_pid, control::Tracker::kanayama}) {
      const sim::TrackingResult r = sim::simulate_tracking(control::make_path(name), name, tr, seed);
      tracking.push_back({{"path", r.path}, {"controller", r.controller}, {"rms_mm", r.rms_mm}, {"max_mm", r.max_mm},
                          {"heading_rms_deg", r.heading_rms_deg}, {"time_s", r.time_s}, {"completed", r.completed}});
    }
  // The cost of one tracking step (controller + odometry update), median of batches.
  const control::Path path = control::make_path("lawnmower");
  control::TrackingController controller(path, control::Tracker::mixed_pid);
  control::DriveParams drive;
  sim::DrivePlant plant(drive, {}, seed);
  control::Odometry odometry(drive, {});
  std::vector<double> ns;
  double t = 0;
  for (int batch = 0; batch < 50; ++batch) {
    double v_l = 0, v_r = 0;
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < 100; ++i, t += 0.01) {
      controller.step(odometry.pose(), t, 0.01, v_l, v_r);
      odometry.update(plant.ticks_left(), plant.ticks_right(), plant.gyro(), 0.01);
    }
    const auto t1 = std::chrono::steady_clock::now();
    ns.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count() / 100.0);
    for (int i = 0; i < 100; ++i) plant.step(v_l, v_r, 0.01);  // keep the sensors moving (not timed)
  }
  std::sort(ns.begin(), ns.end());
  // The magnet array: lift-off and touch-down, and the worst fault-detection latency.
  const sim::MagnetRunResult lift = sim::simulate_transition(control::MagnetMode::touched, control::MagnetMode::untouched, 1.0, seed);
  const sim::MagnetRunResult touch = sim::simulate_transition(control::MagnetMode::untouched, control::MagnetMode::touched, 1.0, seed);
  double worst_detect = 0;
  bool all_safe = true;
  nlohmann::json faults = nlohmann::json::array();
  for (control::MagnetFault f : {control::MagnetFault::sensor_stuck, control::MagnetFault::sensor_out_of_range,
                                 control::MagnetFault::sensor_disagree, control::MagnetFault::motor_stalled}) {
    const sim::FaultRunResult r = sim::simulate_fault(f, seed);
    const bool right = r.detected == f;
    worst_detect = std::max(worst_detect, r.detect_ms < 0 || !right ? 1e9 : r.detect_ms);
    all_safe = all_safe && r.safe && right;
    faults.push_back({{"fault", control::to_string(f)}, {"detected", control::to_string(r.detected)}, {"detect_ms", r.detect_ms}, {"safe", r.safe}});
  }
  const nlohmann::json magnet = {{"settle_s", lift.settle_s},
                                 {"min_gap_mm", lift.min_gap_mm},
                                 {"retouched", lift.retouched},
                                 {"side_mismatch_mm", std::max(lift.side_mismatch_mm, touch.side_mismatch_mm)},
                                 {"touch_s", touch.touch_s},
                                 {"fault_detect_ms", worst_detect},
                                 {"faults_safe", all_safe},
                                 {"faults", faults}};
  return {{"tracking", tracking}, {"magnet", magnet}, {"step_ns", ns[ns.size() / 2]}, {"seed", seed}};
}

}  // namespace ara::bench
