#include "generated.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <random>

#include <fmt/format.h>

#include "ara/core/random.hpp"
#include "ara/world/builders.hpp"

namespace ara::bench {

world::World generated_world(std::uint64_t seed) {
  std::mt19937_64 rng(core::mix64(seed ^ 0x6e4e7a7edULL));
  auto u = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  const double length = u(1.0, 1.6), width = u(0.5, 0.9);
  const double yaw = u(-std::numbers::pi, std::numbers::pi);
  const double wall_height = u(0.5, 0.8), wall_width = u(0.7, 1.0), lean = u(-10, 10) * std::numbers::pi / 180, gap = u(0.0, 0.03);
  const Eigen::Isometry3d T_world_structure(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  world::World w;
  // The floor: x in [-0.4, length - 0.4] (the start rule puts foot B's rear 2 cm inside its -x end).
  std::vector<core::Polygon2> holes;
  if (width > 0.75) {
    const double side = u(0, 1) < 0.5 ? -1.0 : 1.0;
    holes = world::bolt_pattern({u(-0.3, 0.3) * length, side * (0.5 * width - 0.07)}, 2, 3, 0.06, 0.022);  // face coordinates
  }
  const Eigen::Isometry3d T_floor = T_world_structure * Eigen::Translation3d(0.5 * length - 0.4, 0, 0);
  w.members.push_back(world::plate("floor", T_floor, length, width, 0.012, holes, world::Corrosion{core::mix64(seed + 1), u(0.1, 0.4), 0.04}));
  // The wall: its face towards the floor, member x up; leaning by `lean` about the floor's y.
  const double x_end = length - 0.4 + gap;
  const Eigen::Isometry3d T_wall = T_world_structure * Eigen::Translation3d(x_end, 0, 0) * Eigen::AngleAxisd(lean, Eigen::Vector3d::UnitY()) *
                                   Eigen::Translation3d(0, 0, 0.5 * wall_height) * Eigen::AngleAxisd(-std::numbers::pi / 2, Eigen::Vector3d::UnitY());
  w.members.push_back(world::plate("wall", T_wall, wall_height, wall_width, 0.012, {}, world::Corrosion{core::mix64(seed + 2), u(0.1, 0.4), 0.04}));
  world::Marker mk;
  mk.id = static_cast<int>(core::mix64(seed + 3) % 50);
  mk.member = "floor";
  // In view from the start: foot A stands 0.46 m inside the floor's rear end, the camera sees 0.32 m
  // ahead of it and beyond.
  mk.xy = Eigen::Vector2d(-0.5 * length + 0.46 + u(0.3, 0.45), u(-1, 1) * std::min(0.15, 0.5 * width - 0.07));
  mk.yaw = u(-0.3, 0.3);
  w.markers.push_back(mk);
  world::validate(w);
  return w;
}

namespace {
double median_of(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}
}  // namespace

nlohmann::json batch_summary(const std::vector<nlohmann::json>& reports) {
  std::map<std::string, int> status, reasons;
  std::vector<double> coverage, ceiling, of_ceiling, iou, rt;
  int fell = 0, attempted = 0, succeeded = 0;
  nlohmann::json runs = nlohmann::json::array();
  for (const auto& r : reports) {
    const std::string s = r.at("status").get<std::string>();
    ++status[s];
    if (s != "completed") {
      std::string why = r.at("reason").get<std::string>();
      why = why.substr(0, std::min(why.find(" ("), why.find(';')));  // the cause, without its numbers
      ++reasons[why.substr(0, 90)];
    }
    fell += r.at("fell").get<bool>();
    attempted += static_cast<int>(r.at("jumps").at("attempted").get<std::size_t>());
    succeeded += r.at("jumps").at("succeeded").get<int>();
    rt.push_back(r.at("realtime_factor").get<double>());
    for (const auto& m : r.at("members"))
      if (m.at("visited").get<bool>()) {
        coverage.push_back(m.at("coverage").get<double>());
        ceiling.push_back(m.at("coverage_ceiling").get<double>());
        if (ceiling.back() > 0) of_ceiling.push_back(coverage.back() / ceiling.back());
        if (!m.at("defect_iou").is_null()) iou.push_back(m.at("defect_iou").get<double>());
      }
    runs.push_back({{"world", r.at("world")}, {"status", s}, {"reason", r.at("reason")}, {"fell", r.at("fell")}});
  }
  const int n = static_cast<int>(reports.size());
  return {{"runs", n},
          {"completed", status["completed"]},
          {"fell", fell},
          {"stuck", status["stuck"]},
          {"aborted", status["aborted"]},
          {"completed_fraction", n ? static_cast<double>(status["completed"]) / n : 0.0},
          {"failure_reasons", reasons},
          {"median_coverage", median_of(coverage)},
          {"median_coverage_ceiling", median_of(ceiling)},
          {"median_coverage_of_ceiling", median_of(of_ceiling)},
          {"median_defect_iou", median_of(iou)},
          {"jumps", {{"attempted", attempted}, {"succeeded", succeeded}}},
          {"median_realtime_factor", median_of(rt)},
          {"list", runs}};
}

std::string batch_text(const nlohmann::json& s) {
  std::string t = fmt::format("batch of {}: {} completed, {} fell, {} stuck, {} aborted; median coverage {:.1f} % (the camera's ceiling {:.1f} %, "
                              "coverage / ceiling {:.1f} %), median defect IoU {:.3f}; jumps {}/{}; median {:.1f}x real time\n",
                              s["runs"].get<int>(), s["completed"].get<int>(), s["fell"].get<int>(), s["stuck"].get<int>(), s["aborted"].get<int>(),
                              100 * s["median_coverage"].get<double>(), 100 * s["median_coverage_ceiling"].get<double>(),
                              100 * s["median_coverage_of_ceiling"].get<double>(), s["median_defect_iou"].get<double>(), s["jumps"]["succeeded"].get<int>(),
                              s["jumps"]["attempted"].get<int>(), s["median_realtime_factor"].get<double>());
  for (const auto& [why, count] : s["failure_reasons"].items()) t += fmt::format("  {:>4} x {}\n", count.get<int>(), why);
  return t;
}

}  // namespace ara::bench
