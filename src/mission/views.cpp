#include "ara/mission/views.hpp"

#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "ara/core/error.hpp"
#include "ara/core/validate.hpp"

namespace ara::mission {

void ViewParams::validate() const {
  core::require_in_range("mission.views.target_seen", target_seen, 0.0, 1.0);
  core::require_positive("mission.views.sample_m", sample_m);
  core::require_in_range("mission.views.turn_step_deg", turn_step_deg, 1.0, 180.0);
  core::require_in_range("mission.views.min_gain", min_gain, 0.0, 1.0);
  core::require_in_range("mission.views.max_moves", max_moves, 0, 1000);
  core::require_in_range("mission.views.image_margin", image_margin, 0.0, 0.45);
  core::require_non_negative("mission.views.move_overhead_s", move_overhead_s);
  core::require_positive("mission.views.budget_s", budget_s);
  core::require_positive("mission.views.turn_rate", turn_rate);
  core::require_non_negative("mission.views.home_within_m", home_within_m);
  core::require_in_range("mission.views.return_within_m", return_within_m, 0.0, 1.0);
  core::require_non_negative("mission.views.max_turn_deg", max_turn_deg);
}

namespace {

struct Frame {
  Eigen::Isometry3d T_camera_world;
};

Frame frame_at(const ViewModel& m, const control::Pose2& q) { return {(m.world(q) * m.T_base_camera).inverse()}; }

bool in_view(const ViewModel& m, const ViewParams& p, const Frame& f, const Eigen::Vector3d& p_world) {
  const Eigen::Vector3d c = f.T_camera_world * p_world;
  if (c.z() <= 1e-6 || c.norm() > m.range_m) return false;
  const Eigen::Vector2d uv = m.camera.project(c);
  const double mu = p.image_margin * m.camera.width, mv = p.image_margin * m.camera.height;
  return uv.x() >= mu && uv.x() <= m.camera.width - mu && uv.y() >= mv && uv.y() <= m.camera.height - mv;
}

}  // namespace

bool sees(const ViewModel& model, const ViewParams& params, const control::Pose2& q, const Eigen::Vector3d& p_world) {
  return in_view(model, params, frame_at(model, q), p_world);
}

std::vector<control::Pose2> move_frames(const ViewModel& m, const control::Pose2& q, double turn, double drive) {
  std::vector<control::Pose2> out;
  const double a = std::abs(turn);
  for (double k = m.turn_frame_rad; k < a - 1e-9; k += m.turn_frame_rad) out.push_back(m.turned(q, std::copysign(k, turn)));
  const control::Pose2 t = a > 0 ? m.turned(q, turn) : q;
  if (a > 0) out.push_back(t);
  for (double s = m.frame_every_m; s <= drive + 1e-9; s += m.frame_every_m)
    out.push_back({t.x + s * std::cos(t.phi), t.y + s * std::sin(t.phi), t.phi});
  return out;
}

std::optional<ViewMove> next_view(const std::vector<Eigen::Vector3d>& unseen, int face_samples, const control::Pose2& q,
                                  const ViewModel& m, const ViewParams& p) {
  p.validate();
  if (!m.world || !m.turned || !m.turn_fits || !m.room_ahead) throw core::InputError("next_view: the view model lacks a function");
  if (unseen.empty()) return std::nullopt;
  const int need = std::max(1, static_cast<int>(std::ceil(p.min_gain * face_samples)));
  const double step = p.turn_step_deg * std::numbers::pi / 180;
  std::vector<double> turns{0.0};
  for (double a = step; a < std::numbers::pi + 1e-9; a += step) {
    turns.push_back(a);
    turns.push_back(-a);
  }
  // The turn after the drive: none, a quarter either way, or about (either way).
  const std::vector<double> afters{0.0, 0.5 * std::numbers::pi, -0.5 * std::numbers::pi, std::numbers::pi, -std::numbers::pi};
  const auto turn_s = [&](double a) { return a != 0.0 ? std::abs(a) / p.turn_rate + p.move_overhead_s : 0.0; };
  std::optional<ViewMove> best;
  double best_score = 0.0;
  std::vector<char> seen(unseen.size());
  std::vector<int> stamp(unseen.size(), -1);
  int stamp_id = 0;
  for (double turn : turns) {
    if (turn != 0.0 && !m.turn_fits(q, turn)) continue;
    const control::Pose2 t = turn != 0.0 ? m.turned(q, turn) : q;
    const double room = m.room_ahead(t);
    std::fill(seen.begin(), seen.end(), 0);
    int gain = 0;
    auto add = [&](const control::Pose2& at) {
      const Frame f = frame_at(m, at);
      for (std::size_t i = 0; i < unseen.size(); ++i)
        if (!seen[i] && in_view(m, p, f, unseen[i])) seen[i] = 1, ++gain;
    };
    for (const control::Pose2& at : move_frames(m, q, turn, 0.0)) add(at);
    for (int k = 0;; ++k) {
      const double drive = k * m.frame_every_m;
      if (drive > room + 1e-9) break;
      const control::Pose2 end{t.x + drive * std::cos(t.phi), t.y + drive * std::sin(t.phi), t.phi};
      if (k > 0) add(end);
      const double seconds = turn_s(turn) + (k > 0 ? drive / m.speed + p.move_overhead_s : 0.0);
      for (double after : afters) {
        if (turn == 0.0 && k == 0 && after == 0.0) continue;
        if (after != 0.0 && !m.turn_fits(end, after)) continue;
        const control::Pose2 last = after != 0.0 ? m.turned(end, after) : end;
        if (std::abs(turn) + std::abs(after) + (m.return_turn ? m.return_turn(last) : 0.0) > m.turn_left + 1e-9) continue;
        // The samples the turn after shows that the turn and the drive did not (each counted once).
        int more = 0;
        if (after != 0.0) {
          ++stamp_id;
          for (const control::Pose2& at : move_frames(m, end, after, 0.0)) {
            const Frame f = frame_at(m, at);
            for (std::size_t i = 0; i < unseen.size(); ++i)
              if (!seen[i] && stamp[i] != stamp_id && in_view(m, p, f, unseen[i])) stamp[i] = stamp_id, ++more;
          }
        }
        const double total_s = seconds + turn_s(after);
        if (gain + more < need || (gain + more) / total_s <= best_score) continue;
        if (m.can_return && !m.can_return(last)) continue;
        best_score = (gain + more) / total_s;
        best = ViewMove{turn, drive, after, gain + more, total_s};
      }
    }
  }
  return best;
}

std::vector<Eigen::Isometry3d> stances_on(const Eigen::Isometry3d& T_world_member, const core::Region& face, const Eigen::Isometry3d& T_a_b,
                                          const Eigen::Vector2d& foot_body, double step_m, double step_rad) {
  core::require_positive("stances_on: step_m", step_m);
  core::require_positive("stances_on: step_rad", step_rad);
  core::require_positive("stances_on: foot_body length", foot_body.x());
  core::require_positive("stances_on: foot_body width", foot_body.y());
  const Eigen::AlignedBox2d box = face.bounds();
  std::vector<Eigen::Isometry3d> out;
  if (box.isEmpty()) return out;
  const Eigen::Vector2d half = 0.5 * foot_body;
  const Eigen::Vector2d b = T_a_b.translation().head<2>();  // foot B in foot A's frame (the face's plane)
  const Eigen::Matrix2d R_ab = T_a_b.linear().topLeftCorner<2, 2>();
  const int headings = std::max(1, static_cast<int>(std::round(2 * std::numbers::pi / step_rad)));
  for (double y = box.min().y(); y <= box.max().y() + 1e-9; y += step_m)
    for (double x = box.min().x(); x <= box.max().x() + 1e-9; x += step_m) {
      const Eigen::Vector2d a(x, y);
      if (!face.contains(a)) continue;
      for (int k = 0; k < headings; ++k) {
        const double phi = 2 * std::numbers::pi * k / headings;
        const Eigen::Rotation2Dd R(phi);
        bool ok = true;
        for (int foot = 0; foot < 2 && ok; ++foot)
          for (double u : {-1.0, 1.0})
            for (double v : {-1.0, 1.0}) {
              const Eigen::Vector2d c = Eigen::Vector2d(u * half.x(), v * half.y());
              ok = ok && face.contains(a + R * (foot == 0 ? c : Eigen::Vector2d(b + R_ab * c)));
            }
        if (ok) out.push_back(T_world_member * Eigen::Translation3d(x, y, 0.0) * Eigen::AngleAxisd(phi, Eigen::Vector3d::UnitZ()));
      }
    }
  return out;
}

std::vector<char> seeable(const std::vector<Eigen::Vector3d>& points, const std::vector<Eigen::Vector3d>& normals, const std::vector<Eigen::Isometry3d>& stances,
                          const core::CameraIntrinsics& camera, const Eigen::Isometry3d& T_base_camera, double range_m) {
  core::require_positive("seeable: range_m", range_m);
  if (normals.size() != points.size())
    throw core::InputError(fmt::format("seeable: {} points but {} normals", points.size(), normals.size()));
  ViewModel m;
  m.camera = camera;
  m.range_m = range_m;
  ViewParams whole;
  whole.image_margin = 0.0;
  std::vector<char> seen(points.size(), 0);
  std::size_t left = points.size();
  for (const Eigen::Isometry3d& T_world_a : stances) {
    if (left == 0) break;
    const Eigen::Isometry3d T_world_camera = T_world_a * T_base_camera;
    const Frame f{T_world_camera.inverse()};
    const Eigen::Vector3d eye = T_world_camera.translation();
    for (std::size_t i = 0; i < points.size(); ++i)
      if (!seen[i] && (points[i] - eye).squaredNorm() <= range_m * range_m && normals[i].dot(eye - points[i]) > 0 && in_view(m, whole, f, points[i]))
        seen[i] = 1, --left;
  }
  return seen;
}

}  // namespace ara::mission
