// ara control track | magnet: the controllers against their plant models, with plots.
#include <fmt/format.h>

#include "ara/control/magnet.hpp"
#include "ara/control/mobile.hpp"
#include "ara/core/error.hpp"
#include "ara/sim/drive_plant.hpp"
#include "ara/sim/magnet_plant.hpp"
#include "cli.hpp"
#include "plot.hpp"

namespace ara::app {

nlohmann::json tracking_json(const sim::TrackingResult& r) {
  return {{"status", r.completed ? "completed" : "timeout"}, {"path", r.path}, {"controller", r.controller}, {"rms_mm", r.rms_mm},       {"max_mm", r.max_mm},
          {"heading_rms_deg", r.heading_rms_deg}, {"time_s", r.time_s}, {"completed", r.completed},
          {"odometry_error_mm", r.odometry_error_mm}};
}

namespace {
control::MagnetMode magnet_mode(const std::string& name) {
  if (name == "touched") return control::MagnetMode::touched;
  if (name == "untouched") return control::MagnetMode::untouched;
  throw core::InputError(fmt::format("unknown magnet mode '{}' (touched, untouched)", name));
}
}  // namespace

nlohmann::json magnet_json(const sim::MagnetRunResult& r) {
  return {{"status", control::to_string(r.final_status)}, {"settle_s", r.settle_s},         {"min_gap_mm", r.min_gap_mm},   {"retouched", r.retouched},
          {"side_mismatch_mm", r.side_mismatch_mm}, {"touch_s", r.touch_s}, {"final_status", control::to_string(r.final_status)},
          {"final_gap_mm", {r.final_gap_left_mm, r.final_gap_right_mm}}, {"fault", control::to_string(r.fault)}, {"seed", r.seed}};
}

void add_control_verb(CLI::App& app, Output& out, std::function<void()>& run) {
  CLI::App* control = app.add_subcommand("control", "controllers against their plant models (sensor noise on)");
  control->require_subcommand(1);
  struct TrackArgs {
    std::string path = "lawnmower", controller = "mixed-pid", plot;
    std::uint64_t seed = 1;
  };
  auto a = std::make_shared<TrackArgs>();
  CLI::App* track = control->add_subcommand("track", "mobile trajectory tracking on a path");
  track->add_option("--path", a->path, "straight, arc, s-curve, lawnmower")->capture_default_str();
  track->add_option("--controller", a->controller, "mixed-pid (the paper's) or kanayama")->capture_default_str();
  track->add_option("--seed", a->seed, "noise seed")->capture_default_str();
  track->add_option("--plot", a->plot, "reference and actual path, errors over time (PNG)");
  track->callback([a, &out, &run] {
    run = [a, &out] {
      const control::Path path = control::make_path(a->path);
      const sim::TrackingResult r = sim::simulate_tracking(path, a->path, control::tracker_from_string(a->controller), a->seed,
                                                             config().control.tracking, config().control.drive);
      if (!a->plot.empty()) {
        Series ref{"reference", {}, {}, 5}, actual{"actual (true pose)", {}, {}, 0}, est{"odometry estimate", {}, {}, 2};
        for (const auto& p : path.points()) ref.x.push_back(p.x()), ref.y.push_back(p.y());
        Series cross{"cross-track error (mm)", {}, {}, 1}, heading{"heading error (deg)", {}, {}, 3};
        for (const auto& s : r.samples) {
          actual.x.push_back(s.x), actual.y.push_back(s.y);
          est.x.push_back(s.x_est), est.y.push_back(s.y_est);
          cross.x.push_back(s.t), cross.y.push_back(1000 * s.cross_track);
          heading.x.push_back(s.t), heading.y.push_back(s.heading_error * 180 / 3.141592653589793);
        }
        write_plot(a->plot, {{ref, actual, est}, {cross}, {heading}},
                   {fmt::format("{} / {}: path (m)", a->path, a->controller), "cross-track error over time (s)", "heading error over time (s)"},
                   {true, false, false});
      }
      out.emit(tracking_json(r), fmt::format("{} with {}: cross-track RMS {:.2f} mm, max {:.2f} mm, heading RMS {:.2f} deg, {:.1f} s{}",
                                             a->path, a->controller, r.rms_mm, r.max_mm, r.heading_rms_deg, r.time_s,
                                             r.completed ? "" : " (not completed)"));
    };
  });

  struct MagnetArgs {
    std::string from = "touched", to = "untouched", plot;
    double duration = 1.0;
    std::uint64_t seed = 1;
  };
  auto m = std::make_shared<MagnetArgs>();
  CLI::App* magnet = control->add_subcommand("magnet", "magnet-array distance control between touched (0 mm) and untouched (1 mm)");
  magnet->add_option("--from", m->from, "touched or untouched")->capture_default_str();
  magnet->add_option("--to", m->to, "touched or untouched")->capture_default_str();
  magnet->add_option("--duration", m->duration, "s")->capture_default_str()->check(CLI::Range(0.01, 60.0));
  magnet->add_option("--seed", m->seed, "noise seed")->capture_default_str();
  magnet->add_option("--plot", m->plot, "gaps (true and measured) and PWM over time (PNG)");
  magnet->callback([m, &out, &run] {
    run = [m, &out] {
      const sim::MagnetRunResult r = sim::simulate_transition(magnet_mode(m->from), magnet_mode(m->to), m->duration, m->seed,
                                                                  config().sim.magnet_plant, config().control.magnet);
      if (!m->plot.empty()) {
        Series gl{"left gap, true (mm)", {}, {}, 0}, gr{"right gap, true (mm)", {}, {}, 1}, ml{"left gap, measured (mm)", {}, {}, 5},
            pl{"left PWM", {}, {}, 0}, pr{"right PWM", {}, {}, 1};
        for (const auto& s : r.samples) {
          gl.x.push_back(s.t), gl.y.push_back(1000 * s.gap_left_true);
          gr.x.push_back(s.t), gr.y.push_back(1000 * s.gap_right_true);
          ml.x.push_back(s.t), ml.y.push_back(1000 * s.gap_left_measured);
          pl.x.push_back(s.t), pl.y.push_back(s.pwm_left);
          pr.x.push_back(s.t), pr.y.push_back(s.pwm_right);
        }
        write_plot(m->plot, {{ml, gl, gr}, {pl, pr}}, {fmt::format("magnet array {} -> {}: gaps over time (s)", m->from, m->to), "PWM over time (s)"},
                   {false, false});
      }
      out.emit(magnet_json(r), fmt::format("magnet {} -> {}: {}; settle {:.3f} s, touch {:.3f} s, min gap {:.3f} mm, sides {:.3f} mm apart{}",
                                           m->from, m->to, control::to_string(r.final_status), r.settle_s, r.touch_s, r.min_gap_mm,
                                           r.side_mismatch_mm, r.reason.empty() ? "" : " (" + r.reason + ")"));
    };
  });
}

}  // namespace ara::app
