// ara control track | magnet: the controllers against their plant models, with plots.
#include <fmt/format.h>

#include "ara/control/mobile.hpp"
#include "cli.hpp"
#include "plot.hpp"

namespace ara::app {

nlohmann::json tracking_json(const control::TrackingResult& r) {
  return {{"path", r.path},       {"controller", r.controller}, {"rms_mm", r.rms_mm},       {"max_mm", r.max_mm},
          {"heading_rms_deg", r.heading_rms_deg}, {"time_s", r.time_s}, {"completed", r.completed},
          {"odometry_error_mm", r.odometry_error_mm}};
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
      const control::TrackingResult r = control::simulate_tracking(path, a->path, control::tracker_from_string(a->controller), a->seed);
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
}

}  // namespace ara::app
