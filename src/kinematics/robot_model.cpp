#include "ara/kinematics/robot_model.hpp"

#include <algorithm>
#include <set>

#include <console_bridge/console.h>
#include <fmt/format.h>
#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>

#include "ara/core/config.hpp"
#include "ara/core/error.hpp"

namespace ara::kinematics {
namespace {

using core::InputError;

// urdfdom reports what is wrong through console_bridge: collect it for the exception's message.
class Capture : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) messages += (messages.empty() ? "" : "; ") + text;
  }
  std::string messages;
};

Eigen::Isometry3d to_eigen(const urdf::Pose& p) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  T.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z).normalized().toRotationMatrix();
  return T;
}

}  // namespace

std::vector<Eigen::Isometry3d> RobotModel::link_poses(const JointVector& q) const {
  // Joint frames along the chain, then each link's fixed offset.
  std::vector<Eigen::Isometry3d> joint_frames;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (const Joint& j : a_to_b.joints()) {
    T = T * j.origin;
    T.linear() = T.linear() * Eigen::AngleAxisd(q[j.robot_index], j.axis).toRotationMatrix();
    joint_frames.push_back(T);
  }
  std::vector<Eigen::Isometry3d> out;
  for (std::size_t i = 0; i < chain_links.size(); ++i)
    out.push_back((link_joint_[i] < 0 ? Eigen::Isometry3d::Identity() : joint_frames[link_joint_[i]]) * link_offset_[i]);
  return out;
}

RobotModel parse_robot_model(const std::string& xml, const std::string& source, const std::string& base,
                             const std::string& tip) {
  Capture capture;
  console_bridge::useOutputHandler(&capture);
  urdf::ModelInterfaceSharedPtr model;
  try {
    model = urdf::parseURDF(xml);
  } catch (const std::exception& e) {
    capture.messages += e.what();
  }
  console_bridge::restorePreviousOutputHandler();
  if (!model) throw InputError(fmt::format("{}: invalid URDF: {}", source, capture.messages.empty() ? "parse failed" : capture.messages));
  // urdfdom holds a link's children by shared_ptr: a loop in the file (rejected below, or off the
  // chain) kept its links alive after the model was dropped. Cut them on every way out.
  struct CutLoops {
    urdf::ModelInterface& model;
    ~CutLoops() {
      for (auto& [name, link] : model.links_) link->child_links.clear();
    }
  } cut_loops{*model};

  urdf::LinkConstSharedPtr link = model->getLink(tip);
  if (!link) throw InputError(fmt::format("{}: no link named '{}' (the chain's tip)", source, tip));
  if (!model->getLink(base)) throw InputError(fmt::format("{}: no link named '{}' (the chain's base)", source, base));
  // Walk from the tip to the base, collecting joints; fixed joints fold into the next origin.
  std::vector<urdf::JointConstSharedPtr> path;
  std::vector<std::string> links = {tip};
  std::set<std::string> seen = {tip};
  while (link->name != base) {
    const urdf::JointConstSharedPtr j = link->parent_joint;
    if (!j) throw InputError(fmt::format("{}: link '{}' is not below '{}'", source, tip, base));
    path.push_back(j);
    link = model->getLink(j->parent_link_name);
    if (!link) throw InputError(fmt::format("{}: joint '{}' names an unknown parent link '{}'", source, j->name, j->parent_link_name));
    if (!seen.insert(link->name).second) throw InputError(fmt::format("{}: a loop through link '{}'", source, link->name));
    links.push_back(link->name);
  }
  std::reverse(path.begin(), path.end());
  std::reverse(links.begin(), links.end());

  RobotModel m;
  std::vector<Joint> joints;
  Eigen::Isometry3d pending = Eigen::Isometry3d::Identity();  // fixed transforms since the last revolute joint
  m.chain_links = links;
  m.link_joint_.push_back(-1);
  m.link_offset_.push_back(Eigen::Isometry3d::Identity());
  for (const auto& j : path) {
    const Eigen::Isometry3d origin = to_eigen(j->parent_to_joint_origin_transform);
    if (j->type == urdf::Joint::FIXED) {
      pending = pending * origin;
    } else if (j->type == urdf::Joint::REVOLUTE) {
      if (!j->limits) throw InputError(fmt::format("{}: joint '{}' has no <limit>", source, j->name));
      if (!(j->limits->lower < j->limits->upper))
        throw InputError(fmt::format("{}: joint '{}': lower limit {} is not below upper {}", source, j->name, j->limits->lower,
                                     j->limits->upper));
      Joint k;
      k.name = j->name;
      k.origin = pending * origin;
      const Eigen::Vector3d axis(j->axis.x, j->axis.y, j->axis.z);
      if (!(axis.norm() > 0.5)) throw InputError(fmt::format("{}: joint '{}' has a zero axis", source, j->name));
      k.axis = axis.normalized();
      k.lower = j->limits->lower;
      k.upper = j->limits->upper;
      k.velocity = j->limits->velocity;
      k.effort = j->limits->effort;
      k.robot_index = static_cast<int>(joints.size());
      joints.push_back(k);
      pending = Eigen::Isometry3d::Identity();
    } else {
      throw InputError(fmt::format("{}: joint '{}' is neither revolute nor fixed (type {})", source, j->name, static_cast<int>(j->type)));
    }
    m.link_joint_.push_back(static_cast<int>(joints.size()) - 1);
    m.link_offset_.push_back(pending);
  }
  if (joints.size() != kDof)
    throw InputError(fmt::format("{}: the chain from '{}' to '{}' has {} revolute joints, the arm has 6", source, base, tip, joints.size()));
  m.a_to_b = SerialChain(base, tip, joints, pending);
  m.b_to_a = m.a_to_b.reversed();
  for (const auto& name : links) {
    const urdf::LinkConstSharedPtr l = model->getLink(name);
    for (const auto& c : l->collision_array) {
      if (!c || !c->geometry) continue;
      if (c->geometry->type != urdf::Geometry::BOX)
        throw InputError(fmt::format("{}: link '{}': only box collision geometry is supported", source, name));
      const auto box = std::dynamic_pointer_cast<const urdf::Box>(c->geometry);
      m.boxes.push_back(CollisionBox{name, to_eigen(c->origin), Eigen::Vector3d(box->dim.x, box->dim.y, box->dim.z)});
    }
  }
  return m;
}

RobotModel load_robot_model(const std::string& path, const std::string& base, const std::string& tip) {
  return parse_robot_model(core::read_text_file(path), path, base, tip);
}

}  // namespace ara::kinematics
