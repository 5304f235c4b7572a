#include "ara/planning/collision.hpp"

#include <fmt/format.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>

#include "ara/core/error.hpp"

namespace ara::planning {

struct CollisionChecker::Impl {
  const kinematics::RobotModel* robot = nullptr;
  struct Part {
    std::string link;
    int link_index = 0;  // in robot->chain_links
    Eigen::Isometry3d origin;
    std::shared_ptr<fcl::Boxd> box;
  };
  std::vector<Part> parts;
  std::vector<std::pair<std::size_t, std::size_t>> self_pairs;
  struct Obstacle {
    std::string name;
    std::shared_ptr<fcl::BVHModel<fcl::OBBRSSd>> model;
  };
  std::vector<Obstacle> obstacles;
  std::size_t foot_standing = 0, foot_landing = 0;  // indices into parts
};

CollisionChecker::CollisionChecker(const kinematics::RobotModel& robot, std::vector<Mesh> environment) : impl_(std::make_unique<Impl>()) {
  impl_->robot = &robot;
  for (const auto& b : robot.boxes) {
    const auto it = std::find(robot.chain_links.begin(), robot.chain_links.end(), b.link);
    if (it == robot.chain_links.end()) throw core::InputError(fmt::format("collision box on link '{}' that is not on the arm's chain", b.link));
    impl_->parts.push_back({b.link, static_cast<int>(it - robot.chain_links.begin()), b.origin,
                            std::make_shared<fcl::Boxd>(b.size.x(), b.size.y(), b.size.z())});
  }
  if (impl_->parts.size() < 2) throw core::InputError("the robot model has fewer than two collision boxes");
  impl_->foot_standing = 0;
  impl_->foot_landing = impl_->parts.size() - 1;
  // Pairs more than one link apart along the chain (neighbours share a joint and always touch).
  for (std::size_t a = 0; a < impl_->parts.size(); ++a)
    for (std::size_t b = a + 1; b < impl_->parts.size(); ++b)
      if (std::abs(impl_->parts[a].link_index - impl_->parts[b].link_index) > 1) impl_->self_pairs.emplace_back(a, b);
  for (auto& m : environment) {
    if (m.vertices.empty() || m.triangles.empty()) throw core::InputError(fmt::format("obstacle '{}' has no triangles", m.name));
    auto model = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
    std::vector<fcl::Vector3d> vs(m.vertices.begin(), m.vertices.end());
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
    impl_->obstacles.push_back({m.name, model});
  }
}

CollisionChecker::~CollisionChecker() = default;

std::size_t CollisionChecker::pairs_checked() const { return impl_->self_pairs.size() + impl_->parts.size() * impl_->obstacles.size(); }

CollisionReport CollisionChecker::check(const kinematics::JointVector& q, const ContactAllowance& allow) const {
  const Impl& im = *impl_;
  const auto links = im.robot->link_poses(q);
  std::vector<fcl::CollisionObjectd> objects;
  objects.reserve(im.parts.size());
  for (const auto& p : im.parts) {
    const Eigen::Isometry3d T = links[p.link_index] * p.origin;
    objects.emplace_back(p.box, fcl::Transform3d(T.matrix()));
  }
  fcl::CollisionRequestd request;
  CollisionReport report;
  for (const auto& [a, b] : im.self_pairs) {
    fcl::CollisionResultd result;
    if (fcl::collide(&objects[a], &objects[b], request, result) > 0) {
      report.collision = true;
      report.first = im.parts[a].link + " / " + im.parts[b].link;
      return report;
    }
  }
  for (const auto& o : im.obstacles) {
    const fcl::CollisionObjectd obstacle(o.model, fcl::Transform3d::Identity());
    for (std::size_t k = 0; k < im.parts.size(); ++k) {
      if (k == im.foot_standing && o.name == allow.standing_surface) continue;
      if (k == im.foot_landing && o.name == allow.landing_surface) continue;
      fcl::CollisionResultd result;
      if (fcl::collide(&objects[k], &obstacle, request, result) > 0) {
        report.collision = true;
        report.first = im.parts[k].link + " / " + o.name;
        return report;
      }
    }
  }
  return report;
}

}  // namespace ara::planning
