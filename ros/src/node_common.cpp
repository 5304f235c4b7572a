#include "ara_ros/node_common.hpp"

#include <cstdlib>

#include <ros/console.h>
#include <xmlrpcpp/XmlRpcValue.h>
#include <yaml-cpp/yaml.h>

#include "ara/core/error.hpp"

namespace ara::ros_bridge {

namespace {

void emit(YAML::Emitter& out, XmlRpc::XmlRpcValue& v) {
  switch (v.getType()) {
    case XmlRpc::XmlRpcValue::TypeStruct:
      out << YAML::BeginMap;
      for (auto& [key, value] : v) out << YAML::Key << key << YAML::Value, emit(out, value);
      out << YAML::EndMap;
      break;
    case XmlRpc::XmlRpcValue::TypeArray:
      out << YAML::Flow << YAML::BeginSeq;
      for (int i = 0; i < v.size(); ++i) emit(out, v[i]);
      out << YAML::EndSeq;
      break;
    case XmlRpc::XmlRpcValue::TypeBoolean: out << static_cast<bool>(v); break;
    case XmlRpc::XmlRpcValue::TypeInt: out << static_cast<int>(v); break;
    case XmlRpc::XmlRpcValue::TypeDouble: out << YAML::Precision(17) << static_cast<double>(v); break;
    case XmlRpc::XmlRpcValue::TypeString: out << YAML::DoubleQuoted << static_cast<std::string>(v); break;
    default: throw core::InputError("parameter server: /ara holds a value of a type YAML has no word for (date or binary)");
  }
}

}  // namespace

std::string ara_parameters_yaml(const ros::NodeHandle& nh) {
  XmlRpc::XmlRpcValue v;
  if (!nh.getParam("/ara", v)) return "";
  if (v.getType() != XmlRpc::XmlRpcValue::TypeStruct) throw core::InputError("parameter server: /ara is not a mapping of sections");
  YAML::Emitter out;
  emit(out, v);
  return out.c_str();
}

NodeConfig node_config_or_exit(const ros::NodeHandle& nh) {
  try {
    return load_node_config(ara_parameters_yaml(nh));
  } catch (const std::exception& e) {
    ROS_FATAL("ara parameters (/ara on the parameter server over the shipped config/*.yaml): %s", e.what());
    std::exit(2);
  }
}

std::string required_param(const ros::NodeHandle& private_nh, const std::string& name) {
  std::string v;
  if (!private_nh.getParam(name, v) || v.empty()) {
    ROS_FATAL("parameter %s/%s is required", private_nh.getNamespace().c_str(), name.c_str());
    std::exit(2);
  }
  return v;
}

}  // namespace ara::ros_bridge
