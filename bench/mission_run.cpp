#include "mission_run.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <set>

#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "ara/core/error.hpp"
#include "ara/core/random.hpp"
#include "ara/core/region_raster.hpp"
#include "ara/inspection/defect_map.hpp"
#include "ara/mission/executive.hpp"
#include "ara/mission/views.hpp"
#include "ara/planning/jump_executor.hpp"
#include "ara/sim/scenarios.hpp"
#include "ara/sim/scene.hpp"
#include "ara/sim/simulation.hpp"
#include "ara/world/corrosion.hpp"

namespace ara::bench {

namespace {

constexpr double kPi = std::numbers::pi;

// Where foot A starts: on the world file's first level member, along its long axis, foot B's rear 2 cm in
// from the edge behind; or at the given x, y, yaw on the level member under it.
Eigen::Isometry3d start_pose(const world::World& w, const core::RobotFacts& facts, const MissionRunOptions& o) {
  const planning::JumpExecutionParams& jp = o.mission.jump;
  if (o.start) {
    for (const auto& m : w.members) {
      if (m.pose.linear().col(2).z() < 0.95) continue;
      const Eigen::Vector3d q = m.pose.inverse() * Eigen::Vector3d((*o.start)[0], (*o.start)[1], m.pose.translation().z());
      if (!m.face.contains(q.head<2>())) continue;
      const double yaw = (*o.start)[2];
      return sim::on_face(m, q.head<2>(), Eigen::Vector3d(std::cos(yaw), std::sin(yaw), 0));
    }
    throw core::InputError(fmt::format("mission: --start {} {} is not on a level member", (*o.start)[0], (*o.start)[1]));
  }
  const world::Member* best = nullptr;
  for (const auto& m : w.members)
    if (m.pose.linear().col(2).z() > 0.95 && !best) best = &m;
  if (!best) throw core::InputError("mission: the world has no level member to start on");
  const Eigen::AlignedBox2d b = best->face.bounds();
  const int axis = b.sizes().x() >= b.sizes().y() ? 0 : 1;
  Eigen::Vector2d uv = b.center();
  uv[axis] = b.min()[axis] - jp.mobile.translation().x() + facts.footprint_length / 2 + 0.02;
  return sim::on_face(*best, uv, best->pose.linear().col(axis));
}

Eigen::Isometry3d perturbed(const Eigen::Isometry3d& T, double metres, double degrees, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Eigen::Vector3d axis = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
  const Eigen::Vector3d shift(u(rng), u(rng), u(rng));
  Eigen::Isometry3d out = T;
  out.translation() += metres * shift / std::max(1.0, shift.norm());
  out.linear() = Eigen::AngleAxisd(u(rng) * degrees * kPi / 180, axis).toRotationMatrix() * T.linear();
  return out;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

struct MemberScore {
  double coverage = 0;
  std::optional<double> iou;
  long tp = 0, fp = 0, fn = 0;  // seen cells: rust said and there, said and not there, there and not said
  int frames = 0;
};

// A marker's decal covers the steel under it: no coverage or IoU is asked of it.
bool under_decal(const world::World& w, const world::Member& m, const Eigen::Vector2d& xy) {
  for (const world::Marker& mk : w.markers)
    if (mk.member == m.name && (Eigen::Rotation2Dd(-mk.yaw) * (xy - mk.xy)).cwiseAbs().maxCoeff() < 0.7 * mk.size) return true;
  return false;
}

// A member's coverage and IoU: the built face's cells looked up in the robot's map (drawn frame).
MemberScore score(const world::World& w, const world::Member& m, const mission::MemberInspection* mi, double cell) {
  MemberScore s;
  if (!mi || !mi->map) return s;
  s.frames = mi->frames;
  const core::RegionRaster raster(m.face, world::kFaceTexel);
  const world::FaceTexture truth(raster, m.corrosion, 0);
  const inspection::SurfaceGrid& g = mi->map->grid();
  const std::vector<std::int8_t> cells = mi->map->cells();
  const Eigen::Isometry3d T_drawn_built = g.T_world_surface.inverse() * m.pose;
  const Eigen::AlignedBox2d b = m.face.bounds();
  long on_face = 0, seen = 0, tp = 0, fp = 0, fn = 0;
  for (double y = b.min().y() + cell / 2; y < b.max().y(); y += cell)
    for (double x = b.min().x() + cell / 2; x < b.max().x(); x += cell) {
      const Eigen::Vector2d xy(x, y);
      if (!raster.contains(xy) || under_decal(w, m, xy)) continue;
      ++on_face;
      const Eigen::Vector2d d = (T_drawn_built * Eigen::Vector3d(x, y, 0)).head<2>() - g.origin;
      const int c = static_cast<int>(std::floor(d.x() / g.cell)), r = static_cast<int>(std::floor(d.y() / g.cell));
      if (c < 0 || r < 0 || c >= g.cols || r >= g.rows) continue;
      const std::int8_t v = cells[static_cast<std::size_t>(r) * g.cols + c];
      if (v < 0) continue;
      ++seen;
      const bool rust = truth.defect_at(xy), said = v == 1;
      tp += rust && said, fp += !rust && said, fn += rust && !said;
    }
  s.coverage = on_face ? static_cast<double>(seen) / on_face : 0;
  if (m.corrosion && tp + fp + fn > 0) s.iou = static_cast<double>(tp) / (tp + fp + fn);
  s.tp = tp, s.fp = fp, s.fn = fn;
  return s;
}

// The coverage ceiling of each member: the fraction of its face (a sample every `step` m, as
// `score` counts it) that the camera sees from some stance of the mobile robot on any standable
// member, nothing occluding (mission::seeable). What lies outside it no mission can map: the
// camera looks down ahead from foot A (0.33-0.68 m ahead on level steel), so the steel under the
// robot's start is seen only from far enough along a face to turn round and look back.
std::vector<double> coverage_ceilings(const world::World& w, const mission::Drawing& drawing, const mission::MissionParams& mp,
                                      const core::RobotFacts& facts, double step) {
  std::vector<Eigen::Isometry3d> stances;
  for (const world::Member& m : w.members) {
    const int di = drawing.find(m.name);
    if (di < 0 || !drawing.members[di].standable) continue;
    const std::vector<Eigen::Isometry3d> on = mission::stances_on(m.pose, m.face, mp.jump.mobile, facts.foot_body.head<2>(), 0.03, 15 * kPi / 180);
    stances.insert(stances.end(), on.begin(), on.end());
  }
  std::vector<double> out;
  for (const world::Member& m : w.members) {
    const core::RegionRaster raster(m.face, world::kFaceTexel);
    const Eigen::AlignedBox2d b = m.face.bounds();
    std::vector<Eigen::Vector3d> points, normals;
    for (double y = b.min().y() + step / 2; y < b.max().y(); y += step)
      for (double x = b.min().x() + step / 2; x < b.max().x(); x += step)
        if (raster.contains({x, y}) && !under_decal(w, m, {x, y})) {
          points.push_back(m.pose * Eigen::Vector3d(x, y, 0));
          normals.push_back(m.pose.linear().col(2));
        }
    const std::vector<char> seen = mission::seeable(points, normals, stances, mp.camera, facts.T_base_camera, mp.inspect_range_m);
    out.push_back(points.empty() ? 0.0 : static_cast<double>(std::count(seen.begin(), seen.end(), 1)) / points.size());
  }
  return out;
}

// ---- pictures ----
cv::Scalar mode_colour(int mode) {
  switch (static_cast<mission::Mode>(mode)) {
    case mission::Mode::mobile: return {60, 170, 40};
    case mission::Mode::inchworm: return {0, 140, 255};
    case mission::Mode::hold: return {0, 0, 220};
    default: return {200, 120, 0};
  }
}

// A view of the structure: `view` turns the world so that its x is right and its y up on the
// image; `box` is the projected extent to fit.
struct Canvas {
  Eigen::Matrix3d view;
  Eigen::AlignedBox2d box;
  int W, H, margin;
  double scale;
  Canvas(const Eigen::Matrix3d& v, const Eigen::AlignedBox2d& b, int w, int h, int m = 40) : view(v), box(b), W(w), H(h), margin(m) {
    scale = std::min((W - 2 * margin) / std::max(1e-6, box.sizes().x()), (H - 2 * margin - 30) / std::max(1e-6, box.sizes().y()));
  }
  Eigen::Vector2d project(const Eigen::Vector3d& p) const { return (view * p).head<2>(); }
  cv::Point px(const Eigen::Vector3d& p) const {
    const Eigen::Vector2d q = project(p);
    return {static_cast<int>(margin + (q.x() - box.min().x()) * scale), static_cast<int>(H - margin - (q.y() - box.min().y()) * scale)};
  }
};

Eigen::AlignedBox2d extent(const world::World& w, const Eigen::Matrix3d& view) {
  Eigen::AlignedBox2d box;
  for (const auto& m : w.members)
    for (const auto& v : m.face.outline) box.extend((view * (m.pose * Eigen::Vector3d(v.x(), v.y(), 0))).head<2>());
  return box;
}

// The members, far first (by depth along the view's z), with the robot's defect maps laid on them.
cv::Mat draw_members(const Canvas& cv_, const world::World& w, const mission::MissionReport& rep, const mission::Drawing& drawing) {
  cv::Mat img(cv_.H, cv_.W, CV_8UC3, cv::Scalar(255, 255, 255));
  std::vector<int> order(w.members.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::sort(order.begin(), order.end(),
            [&](int a, int b) { return (cv_.view * w.members[a].pose.translation()).z() < (cv_.view * w.members[b].pose.translation()).z(); });
  for (int i : order) {
    const auto& m = w.members[i];
    std::vector<cv::Point> poly;
    for (const auto& v : m.face.outline) poly.push_back(cv_.px(m.pose * Eigen::Vector3d(v.x(), v.y(), 0)));
    const double facing = std::abs((cv_.view * m.pose.linear().col(2)).z());
    const int shade = static_cast<int>(235 - 60 * (1 - facing));
    cv::fillPoly(img, std::vector<std::vector<cv::Point>>{poly}, cv::Scalar(shade, shade, shade), cv::LINE_AA);
    cv::polylines(img, poly, true, cv::Scalar(90, 90, 90), 1, cv::LINE_AA);
    const int di = drawing.find(m.name);
    if (di >= 0 && rep.members.size() > static_cast<std::size_t>(di) && rep.members[di].map) {
      const inspection::DefectMap& map = *rep.members[di].map;
      const auto cells = map.cells();
      const auto& g = map.grid();
      const int rad = std::max(1, static_cast<int>(0.5 * g.cell * cv_.scale));
      for (int r = 0; r < g.rows; ++r)
        for (int c = 0; c < g.cols; ++c) {
          const std::int8_t v = cells[static_cast<std::size_t>(r) * g.cols + c];
          if (v < 0) continue;
          const Eigen::Vector2d xy = g.centre(c, r);
          const cv::Point q = cv_.px(g.T_world_surface * Eigen::Vector3d(xy.x(), xy.y(), 0));
          cv::rectangle(img, q - cv::Point(rad, rad), q + cv::Point(rad, rad), v ? cv::Scalar(40, 60, 190) : cv::Scalar(200, 215, 200), cv::FILLED);
        }
    }
    cv::putText(img, m.name, cv_.px(m.pose * Eigen::Vector3d(m.face.bounds().center().x(), m.face.bounds().center().y(), 0)),
                cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(60, 60, 60), 1, cv::LINE_AA);
  }
  return img;
}

// Foot A's path by mode up to sample `upto` (exclusive), and the jumps' start and landing points.
void draw_path(cv::Mat& img, const Canvas& c, const std::vector<MissionSample>& samples, std::size_t upto) {
  for (std::size_t i = 1; i < std::min(upto, samples.size()); ++i)
    cv::line(img, c.px(samples[i - 1].foot_a), c.px(samples[i].foot_a), mode_colour(samples[i].mode), 3, cv::LINE_AA);
}
void draw_jumps(cv::Mat& img, const Canvas& c, const mission::MissionReport& rep) {
  for (const auto& j : rep.jumps) {
    cv::drawMarker(img, c.px(j.T_world_a_before.translation()), j.succeeded ? cv::Scalar(0, 140, 255) : cv::Scalar(0, 0, 220), cv::MARKER_TILTED_CROSS, 18, 2);
    if (j.succeeded) cv::drawMarker(img, c.px(j.T_world_b_landed.translation()), cv::Scalar(0, 140, 255), cv::MARKER_DIAMOND, 14, 2);
  }
}

// The robot as it truly stood at sample s: the arm through its joints' origins, each foot's body
// (robot.yaml's foot_body) as its sole's outline.
void draw_robot(cv::Mat& img, const Canvas& c, const kinematics::RobotModel& robot, const core::RobotFacts& facts, const MissionSample& s,
                int thickness = 3) {
  const std::vector<Eigen::Isometry3d> links = robot.link_poses(s.q);
  std::vector<cv::Point> arm;
  for (const auto& T : links) arm.push_back(c.px(s.T_world_a * T.translation()));
  const double hl = 0.5 * facts.foot_body.x(), hw = 0.5 * facts.foot_body.y();
  for (const Eigen::Isometry3d& T_foot : {s.T_world_a, Eigen::Isometry3d(s.T_world_a * links.back())}) {
    std::vector<cv::Point> sole;
    for (const auto& [a, b] : {std::pair{1, 1}, {1, -1}, {-1, -1}, {-1, 1}}) sole.push_back(c.px(T_foot * Eigen::Vector3d(a * hl, b * hw, 0)));
    cv::polylines(img, sole, true, cv::Scalar(40, 40, 40), thickness, cv::LINE_AA);
  }
  cv::polylines(img, arm, false, cv::Scalar(30, 30, 30), thickness + 1, cv::LINE_AA);
  for (const auto& p : arm) cv::circle(img, p, thickness + 1, cv::Scalar(0, 120, 230), cv::FILLED, cv::LINE_AA);
}

std::size_t sample_at(const std::vector<MissionSample>& samples, double t) {
  const auto it = std::lower_bound(samples.begin(), samples.end(), t, [](const MissionSample& s, double v) { return s.t < v; });
  return std::min(static_cast<std::size_t>(it - samples.begin()), samples.size() - 1);
}

// The pictures of a finished run, in dir: top.png, oblique.png, storyboard_jumpN.png, mission.mp4.
void write_pictures(const std::filesystem::path& dir, const world::World& w, const kinematics::RobotModel& robot, const core::RobotFacts& facts,
                    const mission::MissionReport& rep, const mission::Drawing& drawing, const std::vector<MissionSample>& samples,
                    const std::string& title) {
  if (samples.empty()) return;
  const Eigen::Matrix3d oblique = (Eigen::AngleAxisd(-0.95, Eigen::Vector3d::UnitX()) * Eigen::AngleAxisd(0.6, Eigen::Vector3d::UnitZ())).toRotationMatrix();
  const char* legend = "foot A: mobile (green), inch-worm (orange), hold (red); jumps: x start, diamond landing; map: red rust, green-grey sound";
  for (const auto& [name, view] : {std::pair<std::string, Eigen::Matrix3d>{"top", Eigen::Matrix3d::Identity()}, {"oblique", oblique}}) {
    const Canvas c(view, extent(w, view), 1000, 760, 50);
    cv::Mat img = draw_members(c, w, rep, drawing);
    draw_path(img, c, samples, samples.size());
    draw_jumps(img, c, rep);
    draw_robot(img, c, robot, facts, samples.back(), 2);
    cv::putText(img, (name == "top" ? "from above | " : "oblique | ") + title, cv::Point(12, 24), cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    cv::putText(img, legend, cv::Point(12, c.H - 14), cv::FONT_HERSHEY_SIMPLEX, 0.42, cv::Scalar(60, 60, 60), 1, cv::LINE_AA);
    cv::imwrite((dir / (name + ".png")).string(), img);
  }
  // Each jump in six moments (the paper's Fig. 14): start, on the way, foot B at its landing, both
  // touched, the follower under way, back in the mobile configuration.
  for (std::size_t k = 0; k < rep.jumps.size(); ++k) {
    const mission::JumpRecord& j = rep.jumps[k];
    auto first = [&](const std::string& text, double fallback) {
      for (const auto& e : rep.events)
        if (e.t >= j.t_start - 1e-9 && e.t <= j.t_end + 1e-9 && e.what.find(text) != std::string::npos) return e.t;
      return fallback;
    };
    const double span = j.t_end - j.t_start;
    const double t_b = first("guarded touch-down of foot_b", j.t_start + 0.4 * span), t_touch = first("foot B touched", j.t_start + 0.5 * span);
    const double t_a = first("guarded touch-down of foot_a", j.t_start + 0.9 * span);
    const std::vector<std::pair<double, std::string>> moments = {{j.t_start, "start: mobile configuration"},
                                                                 {j.t_start + 0.5 * (t_b - j.t_start), "on the way (RRT-Connect)"},
                                                                 {t_b, "foot B at its landing"},
                                                                 {t_touch + 0.3, "foot B touched, A to release"},
                                                                 {0.5 * (t_touch + t_a), "the follower"},
                                                                 {j.t_end, j.succeeded ? "mobile on the new member" : "ended: " + j.status}};
    Eigen::AlignedBox2d box;
    for (std::size_t i = sample_at(samples, j.t_start); i <= sample_at(samples, j.t_end); ++i)
      for (const auto& T : robot.link_poses(samples[i].q)) box.extend((oblique * (samples[i].T_world_a * T.translation())).head<2>());
    box.extend(box.min() - Eigen::Vector2d(0.25, 0.25));
    box.extend(box.max() + Eigen::Vector2d(0.25, 0.25));
    const Canvas c(oblique, box, 480, 380, 20);
    const cv::Mat background = draw_members(c, w, rep, drawing);
    cv::Mat board(2 * c.H, 3 * c.W, CV_8UC3, cv::Scalar(255, 255, 255));
    for (std::size_t m = 0; m < moments.size(); ++m) {
      cv::Mat panel = background.clone();
      const std::size_t i = sample_at(samples, moments[m].first);
      draw_robot(panel, c, robot, facts, samples[i]);
      cv::putText(panel, fmt::format("({}) t = {:.1f} s: {}", static_cast<char>('a' + m), samples[i].t, moments[m].second), cv::Point(8, 20),
                  cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
      cv::rectangle(panel, cv::Point(0, 0), cv::Point(c.W - 1, c.H - 1), cv::Scalar(180, 180, 180), 1);
      panel.copyTo(board(cv::Rect(static_cast<int>(m % 3) * c.W, static_cast<int>(m / 3) * c.H, c.W, c.H)));
    }
    cv::imwrite((dir / fmt::format("storyboard_jump{}.png", k + 1)).string(), board);
  }
  // The whole mission, oblique, one frame per 0.25 s of robot time at 20 frames a second (5x).
  const Canvas c(oblique, extent(w, oblique), 960, 720, 50);
  const cv::Mat background = draw_members(c, w, rep, drawing);
  cv::VideoWriter video((dir / "mission.mp4").string(), cv::VideoWriter::fourcc('m', 'p', '4', 'v'), 20.0, cv::Size(c.W, c.H));
  if (!video.isOpened()) {
    std::fprintf(stderr, "mission: no MP4 writer in this OpenCV build: mission.mp4 not written\n");
    return;
  }
  for (double t = 0; t <= samples.back().t + 1e-9; t += 0.25) {
    const std::size_t i = sample_at(samples, t);
    cv::Mat frame = background.clone();
    draw_path(frame, c, samples, i + 1);
    draw_robot(frame, c, robot, facts, samples[i]);
    cv::putText(frame, fmt::format("t = {:5.1f} s  {}  | {}", samples[i].t, mission::to_string(static_cast<mission::Mode>(samples[i].mode)), title),
                cv::Point(12, 24), cv::FONT_HERSHEY_SIMPLEX, 0.55, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    video.write(frame);
  }
}

}  // namespace

mission::Drawing drawing_of(const world::World& w, const core::RobotFacts& facts, double as_built_m, double as_built_deg, std::uint64_t seed,
                            const mission::DrawingParams& params) {
  mission::Drawing d;
  std::mt19937_64 rng(core::mix64(seed ^ 0xd7a3196ULL));
  for (const auto& m : w.members) {
    mission::DrawnMember dm;
    dm.name = m.name;
    dm.T_world_member = perturbed(m.pose, as_built_m, as_built_deg, rng);
    dm.face = m.face;
    dm.mesh = sim::mesh_of(m);
    const Eigen::Isometry3d T_drawn_built = dm.T_world_member * m.pose.inverse();
    for (auto& v : dm.mesh.vertices) v = T_drawn_built * v;
    d.members.push_back(std::move(dm));
  }
  for (const auto& mk : w.markers) d.markers.markers.push_back({mk.id, mk.dictionary, mk.size, world::marker_pose(w, mk)});
  mission::DrawingParams p = params;
  p.footprint_length = facts.footprint_length;
  p.footprint_width = facts.footprint_width;
  mission::connect(d, p);
  return d;
}

MissionRun run_mission(const world::World& w, const kinematics::RobotModel& robot, const core::RobotFacts& facts,
                       const inspection::Segmenter* segmenter, const MissionRunOptions& o) {
  const auto wall0 = std::chrono::steady_clock::now();
  const Eigen::Isometry3d start = start_pose(w, facts, o);
  sim::SimParams sp = o.sim;
  if (!sp.camera) sp.camera = world::CameraModel{};
  sim::InitialPose ip;
  ip.T_world_foot_a = start;
  ip.q = planning::mobile_configuration(robot, o.mission.jump);
  sim::Simulation sim(w, robot, facts, ip, sp, o.seed);
  for (const auto& f : o.faults) sim.inject(f);

  mission::MissionParams mp = o.mission;
  mp.perception.set_footprint(facts.footprint_length, facts.footprint_width);
  mp.perception.camera = sp.camera->intrinsics;
  mp.camera = sp.camera->intrinsics;
  mp.drive.set_wheels(facts.wheels);
  mp.jump.footprint_length = facts.footprint_length;
  mp.jump.footprint_width = facts.footprint_width;
  mp.foot_body_length_m = facts.foot_body.x();
  mp.foot_body_width_m = facts.foot_body.y();
  mp.seed = o.seed;
  std::mt19937_64 rng(core::mix64(o.seed ^ 0x57a27ULL));
  const Eigen::Isometry3d believed = perturbed(start, o.start_error_m, o.start_error_deg, rng);
  // The operator's placement is on the surface: keep the error in its plane.
  Eigen::Isometry3d prior = start;
  prior.translation() += start.linear() * Eigen::Vector3d((start.inverse() * believed).translation().x(), (start.inverse() * believed).translation().y(), 0);
  const Eigen::Vector3d xb = (start.inverse() * believed).linear().col(0);
  prior.linear() = start.linear() * Eigen::AngleAxisd(std::atan2(xb.y(), xb.x()), Eigen::Vector3d::UnitZ()).toRotationMatrix();

  mission::Drawing drawn = drawing_of(w, facts, o.as_built_m, o.as_built_deg, o.seed, o.drawing);
  if (o.goal && drawn.find(*o.goal) < 0) {
    std::string names;
    for (const auto& m : drawn.members) names += (names.empty() ? "" : ", ") + m.name;
    throw core::InputError(fmt::format("mission: the goal '{}' is not a member of the world ({})", *o.goal, names));
  }
  // A watcher sees every frame the executive takes: the camera it is given passes each one on.
  struct WatchedCamera : hal::DepthCamera {
    hal::DepthCamera* camera = nullptr;
    std::function<void(const hal::DepthFrame&)> seen;
    hal::DepthFrame capture() override {
      hal::DepthFrame f = camera->capture();
      seen(f);
      return f;
    }
  } watched;
  hal::Robot body = sim.robot();
  const hal::Robot hal_body = body;
  if (o.watcher) {
    watched.camera = body.camera;
    body.camera = &watched;
  }
  mission::Executive ex(body, robot, std::move(drawn), mp, segmenter, prior);
  if (o.watcher) watched.seen = [&](const hal::DepthFrame& f) { o.watcher->frame(f, ex.estimate()); };

  MissionRun run;
  double next_sample = 0, next_progress = 0, next_watch = 0;
  std::size_t events_seen = 0;
  sim.set_observer([&] {
    const double t = sim.time_s();
    if (o.watcher && t + 1e-9 >= next_watch) {
      next_watch += 1.0 / o.watch_rate_hz;
      MissionTick k;
      k.t = t;
      k.mode = ex.mode();
      k.T_world_a_estimate = ex.estimate();
      k.T_world_a_true = sim.foot(hal::Foot::a).T_world_foot;
      k.T_world_b_true = sim.foot(hal::Foot::b).T_world_foot;
      k.q = hal_body.arm->joint_angles();
      for (hal::Foot f : {hal::Foot::a, hal::Foot::b}) {
        k.magnets[static_cast<int>(f)] = hal_body.magnets->read(f);
        k.wheels[static_cast<int>(f)] = hal_body.drive->ticks(f);
      }
      k.wheel_ticks_per_revolution = hal_body.drive->ticks_per_revolution();
      o.watcher->tick(k);
      const auto& events = ex.report().events;
      for (; events_seen < events.size(); ++events_seen) o.watcher->event(events[events_seen]);
    }
    if (t + 1e-9 < next_sample) return;
    next_sample += 1.0 / o.sample_rate_hz;
    MissionSample s;
    s.t = t;
    s.mode = static_cast<int>(ex.mode());
    s.foot_a = sim.foot(hal::Foot::a).T_world_foot.translation();
    s.foot_b = sim.foot(hal::Foot::b).T_world_foot.translation();
    s.estimate = ex.estimate().translation();
    s.T_world_a = sim.foot(hal::Foot::a).T_world_foot;
    s.q = sim.joint_angles_true();
    const auto ga = sim.array_gaps(hal::Foot::a), gb = sim.array_gaps(hal::Foot::b);
    s.gap_a_mm = 500 * (ga.first + ga.second);
    s.gap_b_mm = 500 * (gb.first + gb.second);
    if (ex.mode() != mission::Mode::inchworm && ex.mode() != mission::Mode::hold) s.localization_error_mm = 1e3 * (s.estimate - s.foot_a).norm();
    run.samples.push_back(s);
    if (o.progress) {
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
      if (wall >= next_progress) {
        next_progress = wall + 0.5;
        std::fprintf(stderr, "\r[mission] robot time %6.1f s  wall %6.1f s  %-9s  jumps %zu  frames %d   ", t, wall, mission::to_string(ex.mode()),
                     ex.report().jumps.size(), ex.report().frames);
        std::fflush(stderr);
      }
    }
  });
  const mission::MissionReport& rep = ex.run(o.goal);
  sim.set_observer({});
  if (o.watcher)
    for (; events_seen < rep.events.size(); ++events_seen) o.watcher->event(rep.events[events_seen]);
  if (o.progress) std::fprintf(stderr, "\n");
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();

  const sim::FallReport& fall = sim.fall();
  std::string status = fall.fell ? "fell" : mission::to_string(rep.status);
  nlohmann::json members = nlohmann::json::array();
  std::vector<double> coverage;
  const mission::Drawing& drawing = ex.drawing();
  const std::set<int> route(rep.route.begin(), rep.route.end());
  const std::vector<double> ceilings = coverage_ceilings(w, drawing, mp, facts, 0.02);
  for (std::size_t i = 0; i < w.members.size(); ++i) {
    const int di = drawing.find(w.members[i].name);
    const mission::MemberInspection* mi = di >= 0 ? &rep.members[di] : nullptr;
    const MemberScore s = score(w, w.members[i], mi, mp.map_cell_m);
    const bool visited = mi && mi->visited;
    if (visited) coverage.push_back(s.coverage);
    members.push_back({{"name", w.members[i].name},
                       {"standable", di >= 0 && drawing.members[di].standable},
                       {"in_route", route.count(di) > 0},
                       {"visited", visited},
                       {"frames", s.frames},
                       {"coverage", s.coverage},
                       {"coverage_ceiling", ceilings[i]},
                       {"defect_iou", s.iou ? nlohmann::json(*s.iou) : nlohmann::json(nullptr)},
                       {"defect_cells", {{"true_positive", s.tp}, {"false_positive", s.fp}, {"false_negative", s.fn}}}});
  }
  std::vector<double> loc;
  for (const auto& s : run.samples)
    if (s.localization_error_mm >= 0) loc.push_back(s.localization_error_mm);
  nlohmann::json events = nlohmann::json::array(), jumps = nlohmann::json::array();
  for (const auto& e : rep.events) events.push_back({{"t", e.t}, {"mode", mission::to_string(e.mode)}, {"what", e.what}});
  int succeeded = 0;
  for (const auto& j : rep.jumps) {
    succeeded += j.succeeded;
    jumps.push_back({{"from", j.from}, {"to", j.to}, {"t_start", j.t_start}, {"t_end", j.t_end}, {"succeeded", j.succeeded}, {"status", j.status}, {"reason", j.reason}});
  }
  const double sim_time = sim.time_s();
  // The camera mount's error as the robot ends: the true mount against the calibrated one, before
  // and after the executive's correction. The floor's normal as the robot perceives it, through the
  // mount used, is M z with M = correction * T_bc * E^-1 * T_bc^-1 (E: the true mount's error).
  const Eigen::Isometry3d T_bc = facts.T_base_camera;
  const Eigen::Isometry3d uncorrected = T_bc * sim.camera_mount_error().inverse() * T_bc.inverse();
  const Eigen::Isometry3d corrected = rep.camera_mount_correction * uncorrected;
  auto tilt_deg = [](const Eigen::Isometry3d& M) {
    return std::acos(std::clamp(M.linear().col(2).z(), -1.0, 1.0)) * 180 / std::numbers::pi;
  };
  run.report = {
      {"status", status},
      {"fell", fall.fell},
      {"fall", fall.fell ? nlohmann::json{{"time_s", fall.time_s}, {"cause", fall.cause}} : nlohmann::json(nullptr)},
      {"reason", fall.fell ? fmt::format("fell at {:.2f} s: {}", fall.time_s, fall.cause) : rep.reason},
      {"fault", rep.fault},
      {"seed", o.seed},
      {"members", members},
      {"jumps", {{"attempted", rep.jumps.size()}, {"succeeded", succeeded}, {"list", jumps}}},
      {"localization_error_mm", {{"median", median(loc)}, {"max", loc.empty() ? 0.0 : *std::max_element(loc.begin(), loc.end())}, {"samples", loc.size()}}},
      {"marker_fixes", rep.marker_fixes},
      {"edge_fixes", rep.edge_fixes},
      {"plane_fixes", rep.plane_fixes},
      {"frames", rep.frames},
      {"camera_mount",
       {{"frames", rep.mount_calibration_frames},
        {"tilt_deg", {{"calibrated", tilt_deg(uncorrected)}, {"corrected", tilt_deg(corrected)}}},
        {"height_mm", {{"calibrated", 1e3 * uncorrected.translation().z()}, {"corrected", 1e3 * corrected.translation().z()}}}}},
      {"sim_time_s", sim_time},
      {"wall_time_s", wall},
      {"realtime_factor", wall > 0 ? sim_time / wall : 0.0},
      {"wall_ms_by_part", {{"camera_render", rep.capture_ms}, {"perception", rep.perception_ms}, {"markers", rep.localization_ms},
                           {"cnn_and_map", rep.cnn_ms}, {"jump_planning", rep.planning_ms},
                           {"physics_and_rest", 1e3 * wall - rep.capture_ms - rep.perception_ms - rep.localization_ms - rep.cnn_ms - rep.planning_ms}}},
      {"events", events}};
  if (!o.out_dir.empty()) {
    std::filesystem::create_directories(o.out_dir);
    std::ofstream(std::filesystem::path(o.out_dir) / "report.json") << run.report.dump(2) << "\n";
    const std::string title = fmt::format("mission: {} | jumps {}/{} | robot time {:.0f} s", status, succeeded, rep.jumps.size(), sim_time);
    write_pictures(o.out_dir, w, robot, facts, rep, drawing, run.samples, title);
  }
  return run;
}

}  // namespace ara::bench
