#include "ara/planning/collision.hpp"

#include <algorithm>

#include <fmt/format.h>
#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/narrowphase/collision.h>

#include "ara/core/error.hpp"

namespace ara::planning {

namespace {
// Slack on the early-outs below, far above FCL's contact tolerance: they only skip pairs that are
// certainly apart, so the answer is FCL's own.
constexpr double kEarlyOutSlack = 1e-6;  // m
constexpr std::size_t kMaxBoxes = 16;     // the robot's collision boxes, posed on the stack per check
}  // namespace

struct CollisionChecker::Impl {
  const kinematics::RobotModel* robot = nullptr;
  BaseFoot base = BaseFoot::a;
  struct Part {
    std::string link;
    int link_index = 0;  // in robot->chain_links
    Eigen::Isometry3d origin;
    Eigen::Vector3d half;
    double radius = 0;   // of the bounding sphere, m
    std::shared_ptr<fcl::Boxd> box;
  };
  std::vector<Part> parts;
  std::vector<std::pair<std::size_t, std::size_t>> self_pairs;
  struct Obstacle {
    std::string name;
    // OBB nodes: FCL fits a box's OBB directly, where an OBBRSS would be fitted to its eight
    // corners (an eigen-decomposition per query).
    std::shared_ptr<fcl::BVHModel<fcl::OBBd>> model;
    Eigen::AlignedBox3d bounds;  // axis-aligned, base frame
  };
  std::vector<Obstacle> obstacles;
  std::size_t foot_standing = 0, foot_landing = 0;  // indices into parts
};

CollisionChecker::CollisionChecker(const kinematics::RobotModel& robot, std::vector<Mesh> environment, BaseFoot base)
    : impl_(std::make_unique<Impl>()) {
  impl_->robot = &robot;
  impl_->base = base;
  for (const auto& b : robot.boxes) {
    const auto it = std::find(robot.chain_links.begin(), robot.chain_links.end(), b.link);
    if (it == robot.chain_links.end()) throw core::InputError(fmt::format("collision box on link '{}' that is not on the arm's chain", b.link));
    impl_->parts.push_back({b.link, static_cast<int>(it - robot.chain_links.begin()), b.origin, b.size / 2, b.size.norm() / 2,
                            std::make_shared<fcl::Boxd>(b.size.x(), b.size.y(), b.size.z())});
  }
  if (impl_->parts.size() < 2) throw core::InputError("the robot model has fewer than two collision boxes");
  if (impl_->parts.size() > kMaxBoxes) throw core::InputError(fmt::format("the robot model has {} collision boxes (at most {})", impl_->parts.size(), kMaxBoxes));
  std::stable_sort(impl_->parts.begin(), impl_->parts.end(), [](const Impl::Part& x, const Impl::Part& y) { return x.link_index < y.link_index; });
  // Foot A's box is the first along the chain, foot B's the last.
  impl_->foot_standing = base == BaseFoot::a ? 0 : impl_->parts.size() - 1;
  impl_->foot_landing = base == BaseFoot::a ? impl_->parts.size() - 1 : 0;
  // Pairs more than one link apart along the chain (neighbours share a joint and always touch).
  for (std::size_t a = 0; a < impl_->parts.size(); ++a)
    for (std::size_t b = a + 1; b < impl_->parts.size(); ++b)
      if (std::abs(impl_->parts[a].link_index - impl_->parts[b].link_index) > 1) impl_->self_pairs.emplace_back(a, b);
  for (auto& m : environment) {
    if (m.vertices.empty() || m.triangles.empty()) throw core::InputError(fmt::format("obstacle '{}' has no triangles", m.name));
    auto model = std::make_shared<fcl::BVHModel<fcl::OBBd>>();
    std::vector<fcl::Vector3d> vs;
    Eigen::AlignedBox3d bounds;
    for (const auto& v : m.vertices) {
      if (!v.allFinite()) throw core::InputError(fmt::format("obstacle '{}' has a non-finite vertex", m.name));
      vs.push_back(v);
      bounds.extend(v);
    }
    std::vector<fcl::Triangle> ts;
    for (const auto& t : m.triangles) {
      for (int k = 0; k < 3; ++k)
        if (t[k] < 0 || t[k] >= static_cast<int>(vs.size()))
          throw core::InputError(fmt::format("obstacle '{}': triangle index {} out of range", m.name, t[k]));
      ts.emplace_back(t[0], t[1], t[2]);
    }
    model->beginModel();
    model->addSubModel(vs, ts);
    model->endModel();
    impl_->obstacles.push_back({m.name, model, bounds});
  }
}

CollisionChecker::~CollisionChecker() = default;

std::size_t CollisionChecker::pairs_checked() const { return impl_->self_pairs.size() + impl_->parts.size() * impl_->obstacles.size(); }

BaseFoot CollisionChecker::base() const { return impl_->base; }

CollisionReport CollisionChecker::check(const kinematics::JointVector& q, const ContactAllowance& allow) const {
  const Impl& im = *impl_;
  auto links = im.robot->link_poses(q);
  if (im.base == BaseFoot::b) {
    const Eigen::Isometry3d T_b_a = im.robot->a_to_b.forward(q).inverse();
    for (auto& T : links) T = T_b_a * T;
  }
  std::array<Eigen::Isometry3d, kMaxBoxes> poses;
  for (std::size_t k = 0; k < im.parts.size(); ++k) poses[k] = links[im.parts[k].link_index] * im.parts[k].origin;
  const fcl::CollisionRequestd request;
  CollisionReport report;
  for (const auto& [a, b] : im.self_pairs) {
    // Bounding spheres apart: the boxes are.
    const double reach = im.parts[a].radius + im.parts[b].radius + kEarlyOutSlack;
    if ((poses[a].translation() - poses[b].translation()).squaredNorm() > reach * reach) continue;
    fcl::CollisionResultd result;
    if (fcl::collide(im.parts[a].box.get(), fcl::Transform3d(poses[a].matrix()), im.parts[b].box.get(), fcl::Transform3d(poses[b].matrix()),
                     request, result) > 0) {
      report.collision = true;
      report.first = im.parts[a].link + " / " + im.parts[b].link;
      return report;
    }
  }
  for (std::size_t k = 0; k < im.parts.size(); ++k) {
    // The box's axis-aligned bounds in the base frame.
    const Eigen::Vector3d extent = poses[k].linear().cwiseAbs() * im.parts[k].half + Eigen::Vector3d::Constant(kEarlyOutSlack);
    const Eigen::AlignedBox3d box_bounds(poses[k].translation() - extent, poses[k].translation() + extent);
    for (const auto& o : im.obstacles) {
      if (k == im.foot_standing && o.name == allow.standing_surface) continue;
      if (k == im.foot_landing && o.name == allow.landing_surface) continue;
      if (!box_bounds.intersects(o.bounds)) continue;
      fcl::CollisionResultd result;
      if (fcl::collide(im.parts[k].box.get(), fcl::Transform3d(poses[k].matrix()), o.model.get(), fcl::Transform3d::Identity(), request,
                       result) > 0) {
        report.collision = true;
        report.first = im.parts[k].link + " / " + o.name;
        return report;
      }
    }
  }
  return report;
}

}  // namespace ara::planning
