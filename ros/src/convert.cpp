#include "ara_ros/convert.hpp"

#include <cmath>
#include <cstring>
#include <map>
#include <memory>

#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>

#include "ara/core/error.hpp"

namespace ara::ros_bridge {

ros::Time stamp(double t_s) {
  ros::Time t;
  t.fromSec(t_s);
  if (t < ros::TIME_MIN) t = ros::TIME_MIN;
  return t;
}

sensor_msgs::PointCloud2 to_msg(const core::Cloud& cloud, const std_msgs::Header& header) {
  sensor_msgs::PointCloud2 m;
  m.header = header;
  m.height = static_cast<std::uint32_t>(cloud.height);
  m.width = static_cast<std::uint32_t>(cloud.organised() ? cloud.width : static_cast<int>(cloud.size()));
  for (const char* name : {"x", "y", "z"}) {
    sensor_msgs::PointField f;
    f.name = name;
    f.offset = static_cast<std::uint32_t>(4 * m.fields.size());
    f.datatype = sensor_msgs::PointField::FLOAT32;
    f.count = 1;
    m.fields.push_back(f);
  }
  m.is_bigendian = false;
  m.point_step = 12;
  m.row_step = m.point_step * m.width;
  m.data.resize(static_cast<std::size_t>(m.row_step) * m.height);
  for (std::size_t i = 0; i < cloud.size(); ++i) std::memcpy(&m.data[12 * i], cloud.points[i].data(), 12);
  m.is_dense = cloud.finite_count() == cloud.size();
  return m;
}

core::Cloud from_msg(const sensor_msgs::PointCloud2& m) {
  if (m.is_bigendian) throw core::InputError("PointCloud2: big-endian data is not supported");
  int offset[3] = {-1, -1, -1};
  for (const auto& f : m.fields)
    for (int k = 0; k < 3; ++k)
      if (f.name == std::string(1, static_cast<char>('x' + k))) {
        if (f.datatype != sensor_msgs::PointField::FLOAT32 || f.count != 1)
          throw core::InputError("PointCloud2: field " + f.name + " is not one float32");
        offset[k] = static_cast<int>(f.offset);
      }
  for (int k = 0; k < 3; ++k)
    if (offset[k] < 0) throw core::InputError(std::string("PointCloud2: no field ") + static_cast<char>('x' + k));
  const std::size_t n = static_cast<std::size_t>(m.width) * m.height;
  for (int k = 0; k < 3; ++k)
    if (static_cast<std::uint32_t>(offset[k]) + 4 > m.point_step) throw core::InputError("PointCloud2: a field lies beyond point_step");
  if (m.height > 0 && (static_cast<std::uint64_t>(m.point_step) * m.width > m.row_step ||
                       static_cast<std::uint64_t>(m.row_step) * m.height > m.data.size()))
    throw core::InputError("PointCloud2: " + std::to_string(m.data.size()) + " bytes of data, fewer than width, height and steps say");
  core::Cloud c;
  c.height = m.height > 1 ? static_cast<int>(m.height) : 1;
  c.width = m.height > 1 ? static_cast<int>(m.width) : static_cast<int>(n);
  c.points.resize(n);
  for (std::uint32_t v = 0; v < m.height; ++v)
    for (std::uint32_t u = 0; u < m.width; ++u) {
      const std::uint8_t* p = &m.data[static_cast<std::size_t>(v) * m.row_step + static_cast<std::size_t>(u) * m.point_step];
      Eigen::Vector3f& q = c.points[static_cast<std::size_t>(v) * m.width + u];
      for (int k = 0; k < 3; ++k) std::memcpy(&q[k], p + offset[k], 4);
    }
  return c;
}

sensor_msgs::Image to_msg(const core::RgbImage& image, const std_msgs::Header& header) {
  sensor_msgs::Image m;
  m.header = header;
  m.height = static_cast<std::uint32_t>(image.height);
  m.width = static_cast<std::uint32_t>(image.width);
  m.encoding = "rgb8";
  m.is_bigendian = 0;
  m.step = 3 * m.width;
  m.data = image.data;
  return m;
}

geometry_msgs::Pose to_pose(const Eigen::Isometry3d& T) {
  geometry_msgs::Pose p;
  p.position.x = T.translation().x(), p.position.y = T.translation().y(), p.position.z = T.translation().z();
  const Eigen::Quaterniond q(T.linear());
  p.orientation.x = q.x(), p.orientation.y = q.y(), p.orientation.z = q.z(), p.orientation.w = q.w();
  return p;
}

Eigen::Isometry3d from_pose(const geometry_msgs::Pose& p) {
  const Eigen::Vector3d t(p.position.x, p.position.y, p.position.z);
  Eigen::Quaterniond q(p.orientation.w, p.orientation.x, p.orientation.y, p.orientation.z);
  if (!t.allFinite() || !q.coeffs().allFinite()) throw core::InputError("pose: a coordinate is not finite");
  if (std::abs(q.norm() - 1.0) > 1e-3) throw core::InputError("pose: the quaternion's norm is " + std::to_string(q.norm()) + ", not 1");
  q.normalize();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = q.toRotationMatrix();
  T.translation() = t;
  return T;
}

geometry_msgs::TransformStamped to_transform(const Eigen::Isometry3d& T, const ros::Time& t, const std::string& parent, const std::string& child) {
  geometry_msgs::TransformStamped m;
  m.header.stamp = t;
  m.header.frame_id = parent;
  m.child_frame_id = child;
  const geometry_msgs::Pose p = to_pose(T);
  m.transform.translation.x = p.position.x, m.transform.translation.y = p.position.y, m.transform.translation.z = p.position.z;
  m.transform.rotation = p.orientation;
  return m;
}

Eigen::Isometry3d from_transform(const geometry_msgs::TransformStamped& t) {
  geometry_msgs::Pose p;
  p.position.x = t.transform.translation.x, p.position.y = t.transform.translation.y, p.position.z = t.transform.translation.z;
  p.orientation = t.transform.rotation;
  return from_pose(p);
}

struct UrdfTree::Joint {
  std::string name, parent, child;
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  int arm_index = -1;  // -1: fixed
};

UrdfTree::UrdfTree(const std::string& path) {
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDFFile(path);
  if (!model) throw core::InputError("URDF " + path + ": cannot be read or parsed");
  root_ = model->getRoot() ? model->getRoot()->name : "";
  for (const auto& [name, j] : model->joints_) {
    Joint J;
    J.name = name, J.parent = j->parent_link_name, J.child = j->child_link_name;
    const auto& o = j->parent_to_joint_origin_transform;
    J.origin.translation() = Eigen::Vector3d(o.position.x, o.position.y, o.position.z);
    J.origin.linear() = Eigen::Quaterniond(o.rotation.w, o.rotation.x, o.rotation.y, o.rotation.z).toRotationMatrix();
    J.axis = Eigen::Vector3d(j->axis.x, j->axis.y, j->axis.z);
    if (j->type == urdf::Joint::REVOLUTE || j->type == urdf::Joint::CONTINUOUS) {
      if (name.size() != 2 || name[0] != 'j' || name[1] < '1' || name[1] > '6')
        throw core::InputError("URDF " + path + ": moving joint '" + name + "' is not one of the arm's j1..j6");
      J.arm_index = name[1] - '1';
    } else if (j->type != urdf::Joint::FIXED) {
      throw core::InputError("URDF " + path + ": joint '" + name + "' is neither revolute nor fixed");
    }
    joints_.push_back(J);
  }
  for (int i = 0; i < 6; ++i) {
    const std::string n = "j" + std::to_string(i + 1);
    bool found = false;
    for (const auto& j : joints_) found = found || j.name == n;
    if (!found) throw core::InputError("URDF " + path + ": no arm joint " + n);
    arm_joints_.push_back(n);
  }
}

UrdfTree::~UrdfTree() = default;
UrdfTree::UrdfTree(UrdfTree&&) noexcept = default;

std::vector<geometry_msgs::TransformStamped> UrdfTree::moving(const kinematics::JointVector& q, const ros::Time& t) const {
  std::vector<geometry_msgs::TransformStamped> out;
  for (const auto& j : joints_)
    if (j.arm_index >= 0)
      out.push_back(to_transform(j.origin * Eigen::AngleAxisd(q[j.arm_index], j.axis.normalized()), t, j.parent, j.child));
  return out;
}

std::vector<geometry_msgs::TransformStamped> UrdfTree::fixed(const ros::Time& t) const {
  std::vector<geometry_msgs::TransformStamped> out;
  for (const auto& j : joints_)
    if (j.arm_index < 0) out.push_back(to_transform(j.origin, t, j.parent, j.child));
  return out;
}

sensor_msgs::JointState joint_state(const std::vector<std::string>& names, const kinematics::JointVector& q, const ros::Time& t) {
  sensor_msgs::JointState m;
  m.header.stamp = t;
  m.name = names;
  m.position.assign(q.data(), q.data() + q.size());
  return m;
}

ara_msgs::Decision to_msg(const perception::Decision& d, const std_msgs::Header& header) {
  ara_msgs::Decision m;
  m.header = header;
  m.status = perception::to_string(d.status);
  m.mode = perception::to_string(d.mode);
  m.reason = d.reason;
  m.switch_on = d.paper.switch_on;
  m.plane_available = d.paper.plane_available;
  m.area_available = d.paper.area_available;
  m.height_available = d.paper.height_available;
  m.has_target = d.target.has_value();
  if (d.target) m.target = to_pose(d.target->pose), m.target_margin = d.target->margin_m;
  for (const auto& c : d.candidates) m.candidates.push_back(to_pose(c.pose)), m.candidate_margins.push_back(c.margin_m);
  m.surfaces = static_cast<std::int32_t>(d.surfaces.size());
  m.total_ms = d.timing.total_ms;
  return m;
}

namespace {

visualization_msgs::Marker marker(const std_msgs::Header& h, const std::string& ns, int id, int type, float r, float g, float b) {
  visualization_msgs::Marker m;
  m.header = h;
  m.ns = ns;
  m.id = id;
  m.type = type;
  m.action = visualization_msgs::Marker::ADD;
  m.pose.orientation.w = 1.0;
  m.color.r = r, m.color.g = g, m.color.b = b, m.color.a = 1.0f;
  return m;
}

geometry_msgs::Point point(const Eigen::Vector3d& p) {
  geometry_msgs::Point q;
  q.x = p.x(), q.y = p.y(), q.z = p.z();
  return q;
}

void rectangle(visualization_msgs::Marker& m, const Eigen::Isometry3d& T, double length, double width) {
  const double hl = length / 2, hw = width / 2;
  for (const auto& c : {Eigen::Vector3d(hl, hw, 0.002), Eigen::Vector3d(-hl, hw, 0.002), Eigen::Vector3d(-hl, -hw, 0.002),
                        Eigen::Vector3d(hl, -hw, 0.002), Eigen::Vector3d(hl, hw, 0.002)})
    m.points.push_back(point(T * c));
}

}  // namespace

visualization_msgs::MarkerArray decision_markers(const perception::SwitchingPerception& perception, const Eigen::Isometry3d& T_base_camera,
                                                 const std_msgs::Header& header, double footprint_length, double footprint_width) {
  visualization_msgs::MarkerArray out;
  visualization_msgs::Marker clear;
  clear.header = header;
  clear.action = visualization_msgs::Marker::DELETEALL;
  out.markers.push_back(clear);
  static const float palette[6][3] = {{0.9f, 0.3f, 0.2f}, {0.2f, 0.5f, 0.9f}, {0.3f, 0.8f, 0.3f}, {0.9f, 0.7f, 0.1f}, {0.7f, 0.3f, 0.8f}, {0.2f, 0.8f, 0.8f}};
  const auto& surfaces = perception.surfaces();
  for (std::size_t i = 0; i < surfaces.size(); ++i) {
    const float* c = palette[i % 6];
    visualization_msgs::Marker m = marker(header, "planes", static_cast<int>(i), visualization_msgs::Marker::POINTS, c[0], c[1], c[2]);
    m.scale.x = m.scale.y = 0.004;
    const std::size_t step = std::max<std::size_t>(1, surfaces[i].inliers.size() / 3000);
    for (std::size_t k = 0; k < surfaces[i].inliers.size(); k += step) m.points.push_back(point(T_base_camera * surfaces[i].inliers[k].cast<double>()));
    out.markers.push_back(m);
  }
  const perception::Decision& d = perception.last();
  visualization_msgs::Marker boundary = marker(header, "boundary", 0, visualization_msgs::Marker::POINTS, 0.05f, 0.05f, 0.05f);
  boundary.scale.x = boundary.scale.y = 0.008;
  for (const auto& p : d.paper.boundary) boundary.points.push_back(point(p.cast<double>()));
  out.markers.push_back(boundary);
  int id = 0;
  auto footprint = [&](const Eigen::Isometry3d& T, float r, float g, float b) {
    visualization_msgs::Marker m = marker(header, "footprints", id++, visualization_msgs::Marker::LINE_STRIP, r, g, b);
    m.scale.x = 0.004;
    rectangle(m, T, footprint_length, footprint_width);
    out.markers.push_back(m);
  };
  if (d.target) footprint(d.target->pose, 0.1f, 0.9f, 0.1f);
  for (const auto& c : d.candidates) footprint(c.pose, 0.95f, 0.85f, 0.1f);
  if (d.paper.landing) footprint(d.paper.landing->pose, 0.1f, 0.3f, 0.95f);
  return out;
}

}  // namespace ara::ros_bridge
