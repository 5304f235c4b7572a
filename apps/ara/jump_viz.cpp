#include "jump_viz.hpp"

#include <algorithm>
#include <array>

#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "ara/core/camera.hpp"
#include "ara/core/error.hpp"
#include "ara/core/pose.hpp"

namespace ara::app {

namespace {
struct Polygon {
  std::vector<Eigen::Vector3d> points;  // world
  cv::Scalar fill, edge;
};

// The six faces of a box (centre pose, full sizes) as quads.
void add_box(std::vector<Polygon>& out, const Eigen::Isometry3d& T, const Eigen::Vector3d& size, const cv::Scalar& fill) {
  const Eigen::Vector3d h = size / 2;
  auto corner = [&](int i) { return T * Eigen::Vector3d((i & 1 ? 1 : -1) * h.x(), (i & 2 ? 1 : -1) * h.y(), (i & 4 ? 1 : -1) * h.z()); };
  static const int faces[6][4] = {{0, 1, 3, 2}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 3, 7, 5}};
  for (const auto& f : faces) out.push_back({{corner(f[0]), corner(f[1]), corner(f[2]), corner(f[3])}, fill, {40, 40, 40}});
}

cv::Scalar blend(const cv::Scalar& a, const cv::Scalar& b, double s) { return a * (1 - s) + b * s; }
}  // namespace

void draw_jump(const std::string& path, const world::World& world, const Eigen::Isometry3d& T_world_base, const kinematics::RobotModel& robot,
               const planning::JumpExecution& ex, const std::vector<planning::LandingCandidate>& candidates,
               const Eigen::Vector2d& footprint) {
  std::vector<Polygon> polys;
  const Eigen::Vector3d light = Eigen::Vector3d(0.3, -0.5, 0.8).normalized();
  for (const auto& m : world.members) {
    const world::MemberMesh mesh = world::member_mesh(m);
    for (const auto& t : mesh.triangles) {
      const Eigen::Vector3d a = mesh.vertices[t[0]], b = mesh.vertices[t[1]], c = mesh.vertices[t[2]];  // world frame
      const double shade = 0.55 + 0.4 * std::abs((b - a).cross(c - a).normalized().dot(light));
      polys.push_back({{a, b, c}, cv::Scalar(200, 200, 205) * shade, cv::Scalar(-1, 0, 0)});
    }
  }
  // The robot at samples along each motion; foot-B-based motions are posed from the landed candidate.
  for (const auto& s : ex.segments) {
    const auto& q = s.trajectory.q;
    if (q.empty()) continue;
    const bool follower = s.base == planning::BaseFoot::b;
    if (follower && ex.landed < 0) continue;
    // Samples: the start (mobile configuration) once, then each motion's end and a few states between.
    const int n = s.name == "to_target" || s.name == "follower" ? 3 : 1;
    for (int k = 0; k <= n; ++k) {
      if (s.name != "to_convenient" && k == 0) continue;  // the previous motion's end
      const double f = static_cast<double>(k) / n;
      const kinematics::JointVector& qk = q[static_cast<std::size_t>(f * static_cast<double>(q.size() - 1))];
      Eigen::Isometry3d T_world_chainbase = T_world_base;  // foot A's frame
      if (follower) T_world_chainbase = T_world_base * candidates[ex.landed].pose * robot.b_to_a.forward(qk);
      const auto links = robot.link_poses(qk);
      const cv::Scalar colour = follower ? blend({0, 140, 255}, {160, 40, 140}, f) : blend({200, 120, 30}, {40, 40, 220}, f);
      for (const auto& b : robot.boxes) {
        const auto it = std::find(robot.chain_links.begin(), robot.chain_links.end(), b.link);
        if (it == robot.chain_links.end()) continue;
        add_box(polys, T_world_chainbase * links[static_cast<std::size_t>(it - robot.chain_links.begin())] * b.origin, b.size, colour);
      }
    }
  }
  // The candidate footprints (robot.yaml's foot_footprint), lifted 1 mm off their surface.
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    const Eigen::Isometry3d T = T_world_base * candidates[i].pose * Eigen::Translation3d(0, 0, 0.001);
    Polygon p;
    const double hl = footprint.x() / 2, hw = footprint.y() / 2;
    for (const auto& [x, y] : std::array<std::pair<double, double>, 4>{{{-hl, -hw}, {hl, -hw}, {hl, hw}, {-hl, hw}}})
      p.points.push_back(T * Eigen::Vector3d(x, y, 0));
    p.fill = static_cast<int>(i) == ex.landed ? cv::Scalar(60, 200, 60) : cv::Scalar(150, 150, 150);
    p.edge = {0, 90, 0};
    polys.push_back(p);
  }

  // A fixed oblique camera: behind, left of and above the middle of the jump, looking at it.
  Eigen::Vector3d centre = T_world_base.translation();
  for (const auto& c : candidates) centre += (T_world_base * c.pose).translation();
  centre /= static_cast<double>(candidates.size() + 1);
  const Eigen::Vector3d eye = centre + T_world_base.linear() * Eigen::Vector3d(-0.6, -1.9, 1.2);
  const Eigen::Isometry3d T_camera_world = core::look_at(eye, centre, T_world_base.linear().col(2)).inverse();
  core::CameraIntrinsics cam;
  cam.width = 960, cam.height = 720, cam.fx = cam.fy = 900, cam.cx = 479.5, cam.cy = 359.5;
  struct Drawn {
    double depth;
    std::vector<cv::Point> px;
    const Polygon* poly;
  };
  std::vector<Drawn> drawn;
  for (const auto& p : polys) {
    Drawn d{0, {}, &p};
    bool visible = true;
    for (const auto& w : p.points) {
      const Eigen::Vector3d c = T_camera_world * w;
      visible = visible && c.z() > 0.05;
      if (!visible) break;
      const Eigen::Vector2d uv = cam.project(c);
      d.px.emplace_back(static_cast<int>(std::lround(uv.x())), static_cast<int>(std::lround(uv.y())));
      d.depth += c.z() / static_cast<double>(p.points.size());
    }
    if (visible) drawn.push_back(std::move(d));
  }
  std::sort(drawn.begin(), drawn.end(), [](const Drawn& a, const Drawn& b) { return a.depth > b.depth; });  // far first
  cv::Mat img(cam.height, cam.width, CV_8UC3, cv::Scalar(255, 255, 255));
  for (const auto& d : drawn) {
    cv::fillConvexPoly(img, d.px, d.poly->fill, cv::LINE_AA);
    if (d.poly->edge[0] >= 0) cv::polylines(img, d.px, true, d.poly->edge, 1, cv::LINE_AA);
  }
  const std::string title = ex.landed >= 0 ? fmt::format("jump: landed on candidate {} ({}), {}", ex.landed, candidates[ex.landed].surface,
                                                         planning::to_string(ex.state.phase))
                                           : fmt::format("jump: {} ({})", planning::to_string(ex.state.phase),
                                                         ex.report.empty() ? ex.state.report : ex.report);
  cv::putText(img, title, {12, 26}, cv::FONT_HERSHEY_SIMPLEX, 0.6, {0, 0, 0}, 1, cv::LINE_AA);
  cv::putText(img, "landing foot: blue (early) to red; follower: orange to purple; green: landing footprint", {12, cam.height - 14},
              cv::FONT_HERSHEY_SIMPLEX, 0.5, {0, 0, 0}, 1, cv::LINE_AA);
  if (!cv::imwrite(path, img)) throw core::InputError(fmt::format("{}: cannot write image", path));
}

}  // namespace ara::app
