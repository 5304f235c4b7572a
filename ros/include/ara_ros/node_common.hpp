#pragma once
// What every node does the same way: its ara parameters from the parameter server, and bad ones
// reported before it exits.
#include <string>

#include <ros/node_handle.h>

#include "ara_ros/node_config.hpp"

namespace ara::ros_bridge {

/// The parameter server's /ara namespace (the launch file loads config/*.yaml there) as one YAML
/// document of sections; empty when /ara is not set.
std::string ara_parameters_yaml(const ros::NodeHandle& nh);

/// load_node_config over /ara; on a bad parameter it logs what is wrong and exits with status 2.
NodeConfig node_config_or_exit(const ros::NodeHandle& nh);

/// A private parameter that must be given: logs and exits with status 2 when it is not.
std::string required_param(const ros::NodeHandle& private_nh, const std::string& name);

}  // namespace ara::ros_bridge
