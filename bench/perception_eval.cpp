#include "perception_eval.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "ara/core/robot_facts.hpp"
#include "ara/core/pose.hpp"

namespace ara::bench {
namespace {

std::vector<double> vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

nlohmann::json landing_json(const perception::Landing& l) {
  const auto v = core::to_7(l.pose);
  return {{"position", {v[0], v[1], v[2]}},
          {"orientation_xyzw", {v[3], v[4], v[5], v[6]}},
          {"normal", vec(l.pose.linear().col(2))},
          {"margin_m", l.margin_m},
          {"surface", l.surface}};
}

// The member a detected surface belongs to: the nearest top-face plane whose region holds the
// centroid's projection (within 3 cm of its outline).
int member_of(const world::World& w, const Eigen::Vector3d& centroid_world, const Eigen::Vector3d& normal_world) {
  int best = -1;
  double best_h = 0.05;
  for (std::size_t i = 0; i < w.members.size(); ++i) {
    const world::Member& m = w.members[i];
    if (m.pose.linear().col(2).dot(normal_world) < std::cos(15 * std::numbers::pi / 180)) continue;
    const Eigen::Vector3d q = world::to_member(m, centroid_world);
    if (!m.face.contains(q.head<2>()) && m.face.distance_to_boundary(q.head<2>()) > 0.03) continue;
    if (std::abs(q.z()) < best_h) best_h = std::abs(q.z()), best = static_cast<int>(i);
  }
  return best;
}

double angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) * 180.0 / std::numbers::pi;
}

double median(std::vector<double> v) {
  if (v.empty()) return -1;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

nlohmann::json decision_json(const perception::Decision& d) {
  nlohmann::json planes = nlohmann::json::array(), candidates = nlohmann::json::array(), reasons = d.reasons;
  for (const auto& s : d.surfaces)
    planes.push_back({{"centroid", vec(s.centroid)},
                      {"normal", vec(s.normal)},
                      {"inliers", s.inliers},
                      {"area_m2", s.area_m2},
                      {"height_m", s.height_m},
                      {"attitude_deg", s.attitude_deg},
                      {"standing", s.standing},
                      {"placements", s.footprints}});
  for (const auto& c : d.candidates) candidates.push_back(landing_json(c));
  nlohmann::json paper = {{"plane_available", d.paper.plane_available},
                          {"area_available", d.paper.area_available},
                          {"height_available", d.paper.height_available},
                          {"switch", d.paper.switch_on},
                          {"surface", d.paper.surface},
                          {"boundary_points", d.paper.boundary.size()},
                          {"rectangles_tried", d.paper.area.rectangles.size()},
                          {"target", d.paper.landing ? landing_json(*d.paper.landing) : nlohmann::json(nullptr)}};
  return {{"status", perception::to_string(d.status)},
          {"reason", d.reason},
          {"mode", perception::to_string(d.mode)},
          {"plane_available", d.plane_available},
          {"area_available", d.area_available},
          {"height_available", d.height_available},
          {"switch", d.switch_on},
          {"paper", paper},
          {"target", d.target ? landing_json(*d.target) : nlohmann::json(nullptr)},
          {"candidates", candidates},
          {"planes", planes},
          {"reasons", reasons},
          {"points", {{"input", d.input_points}, {"filtered", d.filtered_points}, {"downsampled", d.downsampled_points}}},
          {"timing_ms",
           {{"total", d.timing.total_ms},
            {"preprocess", d.timing.preprocess_ms},
            {"planes", d.timing.planes_ms},
            {"footing", d.timing.footing_ms},
            {"paper", d.timing.paper_ms},
            {"decision", d.timing.decision_ms}}}};
}

std::vector<SceneOutcome> evaluate_scenes(const EvalOptions& o) {
  const core::RobotFacts facts = core::load_robot_facts(o.robot_yaml);
  const Eigen::Isometry3d T_base_camera = facts.T_base_camera;
  perception::SwitchingParams params = o.params;
  params.set_footprint(facts.footprint_length, facts.footprint_width);
  world::CameraModel noiseless = o.camera;
  noiseless.noise.enabled = false;
  noiseless.dropout = 0;
  const double length = params.footing.length, width = params.footing.width;
  std::vector<SceneOutcome> out;
  perception::SwitchingPerception perception(params);
  for (const world::PerceptionScene& scene : world::perception_scenes(o.seed)) {
    const world::RgbdCamera camera(scene.world, o.camera);
    const Eigen::Isometry3d T_world_camera = scene.T_world_base * T_base_camera;
    const world::RgbdFrame frame = camera.render(T_world_camera, o.seed);
    const perception::Decision& d = perception.perceive(frame.cloud, T_base_camera);
    SceneOutcome so;
    so.name = scene.name;
    so.kind = scene.kind;
    so.expected = scene.expected_mode;
    so.total_ms = d.timing.total_ms;
    auto on_expected = [&](int member) {
      return member >= 0 && std::find(scene.landing_members.begin(), scene.landing_members.end(),
                                      scene.world.members[member].name) != scene.landing_members.end();
    };
    // Ground-truth centroid of a member's visible points: the noise-free frame through the same filters.
    const world::RgbdFrame truth = world::RgbdCamera(scene.world, noiseless).render(T_world_camera, 0);
    // The true centroid of a member's visible area: noise-free points of that member inside the
    // pass-through range, binned in 5 mm cells of its plane; the mean of the occupied cells.
    auto true_area_centroid = [&](int member, Eigen::Vector3d& out_c) {
      const world::Member& m = scene.world.members[member];
      const auto& roi = o.params.preprocess;
      std::vector<std::pair<long, long>> cells;
      for (std::size_t i = 0; i < truth.label.size(); ++i) {
        if ((truth.label[i] & ~world::kDefectBit) != member + 1) continue;
        const Eigen::Vector3f& q = truth.cloud.points[i];
        if (!q.allFinite() || q[roi.pass_axis] < roi.pass_min || q[roi.pass_axis] > roi.pass_max) continue;
        const Eigen::Vector3d f = world::to_member(m, T_world_camera * q.cast<double>());
        cells.emplace_back(std::lround(std::floor(f.x() / 0.005)), std::lround(std::floor(f.y() / 0.005)));
      }
      std::sort(cells.begin(), cells.end());
      cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
      if (cells.empty()) return false;
      Eigen::Vector2d sum = Eigen::Vector2d::Zero();
      for (const auto& [a, b] : cells) sum += Eigen::Vector2d((a + 0.5) * 0.005, (b + 0.5) * 0.005);
      sum /= static_cast<double>(cells.size());
      out_c = m.pose * Eigen::Vector3d(sum.x(), sum.y(), 0);
      return true;
    };
    auto surface_errors = [&](int surface, bool area_centroid, MethodOutcome& m) {
      if (surface < 0) return;
      const perception::SurfaceReport& r = d.surfaces[surface];
      const Eigen::Vector3d c = scene.T_world_base * (area_centroid ? r.centroid : r.mean);
      const Eigen::Vector3d n = scene.T_world_base.linear() * r.normal;
      const int member = member_of(scene.world, c, n);
      if (member < 0) return;
      m.normal_error_deg = angle_deg(n, scene.world.members[member].pose.linear().col(2));
      Eigen::Vector3d truth_c;
      if (true_area_centroid(member, truth_c)) m.centroid_error_mm = 1000.0 * (truth_c - c).norm();
    };

    // Ours.
    so.ours.mode = perception::to_string(d.mode);
    if (d.target) {
      const int member = world::supporting_member(scene.world, scene.T_world_base * d.target->pose, length, width);
      so.ours.unsafe = member < 0;
      so.ours.correct = so.ours.mode == scene.expected_mode && on_expected(member);
      surface_errors(d.target->surface, true, so.ours);
    } else {
      so.ours.correct = scene.expected_mode == "none" && d.mode == perception::Mode::none;
      so.ours.missed = scene.expected_mode != "none";
    }
    // The paper's: S true is mobile; S false is inch-worm to Algorithm 2's pose, or nowhere without one.
    const auto& p = d.paper;
    so.paper.mode = p.switch_on ? "mobile" : (p.area_available ? "inchworm" : "none");
    if (p.landing) {
      const int member = world::supporting_member(scene.world, scene.T_world_base * p.landing->pose, length, width);
      so.paper.unsafe = member < 0;
      so.paper.correct = so.paper.mode == scene.expected_mode && on_expected(member);
    } else {
      so.paper.correct = scene.expected_mode == "none" && so.paper.mode == "none";
      so.paper.missed = scene.expected_mode != "none";
    }
    surface_errors(p.surface, false, so.paper);
    out.push_back(so);
  }
  return out;
}

nlohmann::json summarise(const std::vector<SceneOutcome>& outcomes) {
  auto method = [&](auto pick) {
    int correct = 0, unsafe = 0, missed = 0, landings = 0;
    std::vector<double> normal, centroid;
    for (const auto& o : outcomes) {
      const MethodOutcome& m = pick(o);
      correct += m.correct;
      unsafe += m.unsafe;
      missed += m.missed;
      landings += m.mode != "none";
      if (m.normal_error_deg >= 0) normal.push_back(m.normal_error_deg);
      if (m.centroid_error_mm >= 0) centroid.push_back(m.centroid_error_mm);
    }
    const double n = static_cast<double>(outcomes.size());
    return nlohmann::json{{"decision_accuracy", correct / n},
                          {"unsafe_landings", unsafe},
                          {"unsafe_rate", landings ? static_cast<double>(unsafe) / landings : 0.0},
                          {"missed_landings", missed},
                          {"normal_error_deg", {{"median", median(normal)}, {"max", normal.empty() ? -1 : *std::max_element(normal.begin(), normal.end())}}},
                          {"centroid_error_mm", {{"median", median(centroid)}, {"max", centroid.empty() ? -1 : *std::max_element(centroid.begin(), centroid.end())}}}};
  };
  nlohmann::json scenes = nlohmann::json::array();
  std::vector<double> ms;
  for (const auto& o : outcomes) {
    ms.push_back(o.total_ms);
    scenes.push_back({{"name", o.name}, {"expected", o.expected}, {"ours", o.ours.mode}, {"paper", o.paper.mode},
                      {"ours_correct", o.ours.correct}, {"paper_correct", o.paper.correct},
                      {"ours_unsafe", o.ours.unsafe}, {"paper_unsafe", o.paper.unsafe}});
  }
  return {{"scenes", outcomes.size()},
          {"ours", method([](const SceneOutcome& o) -> const MethodOutcome& { return o.ours; })},
          {"paper", method([](const SceneOutcome& o) -> const MethodOutcome& { return o.paper; })},
          {"median_total_ms", median(ms)},
          {"per_scene", scenes}};
}

}  // namespace ara::bench
