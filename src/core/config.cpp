#include "ara/core/config.hpp"

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include <fmt/format.h>

#include "ara/core/error.hpp"
#include "ara/core/pose.hpp"

namespace ara::core {
namespace {

std::string mark_of(const std::string& source, const YAML::Node& node) {
  const YAML::Mark m = node.Mark();
  if (m.is_null()) return source;
  return fmt::format("{}:{}:{}", source, m.line + 1, m.column + 1);
}

std::string show(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "null";
  if (node.IsScalar()) return "'" + node.Scalar() + "'";
  if (node.IsSequence()) return fmt::format("a list of {} items", node.size());
  return "a mapping";
}

[[noreturn]] void type_error(const std::string& where, const char* expected, const YAML::Node& node) {
  throw InputError(fmt::format("{}: expected {}, got {}", where, expected, show(node)));
}

double to_double(const YAML::Node& node, const std::string& where) {
  if (!node.IsScalar()) type_error(where, "a number", node);
  double value = 0.0;
  try {
    value = node.as<double>();
  } catch (const YAML::Exception&) {
    type_error(where, "a number", node);
  }
  if (!std::isfinite(value)) type_error(where, "a finite number", node);
  return value;
}

Eigen::VectorXd to_fixed(const YAML::Node& node, const std::string& where, int n, const char* expected) {
  if (!node.IsSequence() || static_cast<int>(node.size()) != n) type_error(where, expected, node);
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = to_double(node[i], fmt::format("{}[{}]", where, i));
  return v;
}

Polygon2 to_polygon(const YAML::Node& node, const std::string& where) {
  if (!node.IsSequence()) type_error(where, "a list of [x, y] points", node);
  Polygon2 poly;
  for (size_t i = 0; i < node.size(); ++i)
    poly.push_back(to_fixed(node[i], fmt::format("{}[{}]", where, i), 2, "an [x, y] pair of numbers"));
  return poly;
}

}  // namespace

std::string read_text_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(fmt::format("{}: cannot open file", path));
  std::stringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw InputError(fmt::format("{}: read error", path));
  return buffer.str();
}

YamlMap YamlMap::load_file(const std::string& path) { return parse(read_text_file(path), path); }

YamlMap YamlMap::parse(const std::string& text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(fmt::format("{}:{}:{}: malformed YAML: {}", source, e.mark.line + 1, e.mark.column + 1, e.msg));
  }
  if (!root.IsMap()) throw InputError(fmt::format("{}: the top level must be a mapping, got {}", source, show(root)));
  return YamlMap(root, std::make_shared<const std::string>(source), "");
}

YamlMap::YamlMap(YAML::Node node, std::shared_ptr<const std::string> source, std::string path)
    : node_(std::move(node)), source_(std::move(source)), path_(std::move(path)) {}

std::string YamlMap::key_path(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

std::string YamlMap::where(const std::string& key) const {
  const YAML::Node c = node_[key];
  return fmt::format("{}: {}", mark_of(*source_, c.IsDefined() ? c : node_), key_path(key));
}

bool YamlMap::has(const std::string& key) const {
  asked_.insert(key);
  const YAML::Node c = node_[key];
  return c.IsDefined() && !c.IsNull();
}

YAML::Node YamlMap::child(const std::string& key) const {
  asked_.insert(key);
  const YAML::Node node = node_[key];
  if (!node.IsDefined() || node.IsNull())
    throw InputError(fmt::format("{}: {}: missing required key '{}'", mark_of(*source_, node_),
                                 path_.empty() ? "top level" : path_, key));
  return node;
}

template <>
double YamlMap::get<double>(const std::string& key) const {
  return to_double(child(key), where(key));
}

template <>
int YamlMap::get<int>(const std::string& key) const {
  const YAML::Node n = child(key);
  const double v = to_double(n, where(key));
  if (v != std::floor(v) || std::abs(v) > std::numeric_limits<int>::max()) type_error(where(key), "an integer", n);
  return static_cast<int>(v);
}

template <>
std::uint64_t YamlMap::get<std::uint64_t>(const std::string& key) const {
  const YAML::Node n = child(key);
  if (!n.IsScalar()) type_error(where(key), "a non-negative integer", n);
  try {
    if (!n.Scalar().empty() && n.Scalar()[0] == '-') throw YAML::Exception(YAML::Mark(), "negative");
    return n.as<std::uint64_t>();
  } catch (const YAML::Exception&) {
    type_error(where(key), "a non-negative integer", n);
  }
}

template <>
bool YamlMap::get<bool>(const std::string& key) const {
  const YAML::Node n = child(key);
  if (!n.IsScalar()) type_error(where(key), "true or false", n);
  try {
    return n.as<bool>();
  } catch (const YAML::Exception&) {
    type_error(where(key), "true or false", n);
  }
}

template <>
std::string YamlMap::get<std::string>(const std::string& key) const {
  const YAML::Node n = child(key);
  if (!n.IsScalar()) type_error(where(key), "a string", n);
  return n.Scalar();
}

template <>
std::vector<double> YamlMap::get<std::vector<double>>(const std::string& key) const {
  const YAML::Node n = child(key);
  if (!n.IsSequence()) type_error(where(key), "a list of numbers", n);
  std::vector<double> out;
  for (size_t i = 0; i < n.size(); ++i) out.push_back(to_double(n[i], fmt::format("{}[{}]", where(key), i)));
  return out;
}

template <>
Eigen::Vector2d YamlMap::get<Eigen::Vector2d>(const std::string& key) const {
  return to_fixed(child(key), where(key), 2, "a list of 2 numbers");
}

template <>
Eigen::Vector3d YamlMap::get<Eigen::Vector3d>(const std::string& key) const {
  return to_fixed(child(key), where(key), 3, "a list of 3 numbers");
}

template <>
Polygon2 YamlMap::get<Polygon2>(const std::string& key) const {
  return to_polygon(child(key), where(key));
}

template <>
std::vector<Polygon2> YamlMap::get<std::vector<Polygon2>>(const std::string& key) const {
  const YAML::Node n = child(key);
  if (!n.IsSequence()) type_error(where(key), "a list of polygons", n);
  std::vector<Polygon2> out;
  for (size_t i = 0; i < n.size(); ++i) out.push_back(to_polygon(n[i], fmt::format("{}[{}]", where(key), i)));
  return out;
}

YamlMap YamlMap::map(const std::string& key) const {
  const YAML::Node n = child(key);
  if (!n.IsMap()) type_error(where(key), "a mapping", n);
  return YamlMap(n, source_, key_path(key));
}

std::vector<YamlMap> YamlMap::maps(const std::string& key, bool required) const {
  if (!required && !has(key)) return {};
  const YAML::Node n = child(key);
  if (!n.IsSequence()) type_error(where(key), "a list of mappings", n);
  std::vector<YamlMap> out;
  for (size_t i = 0; i < n.size(); ++i) {
    const std::string item = fmt::format("{}[{}]", key_path(key), i);
    if (!n[i].IsMap())
      throw InputError(fmt::format("{}: {}: expected a mapping, got {}", mark_of(*source_, n[i]), item, show(n[i])));
    out.emplace_back(n[i], source_, item);
  }
  return out;
}

void YamlMap::finish() const {
  for (const auto& kv : node_) {
    const std::string key = kv.first.Scalar();
    if (asked_.count(key)) continue;
    std::string known;
    for (const auto& k : asked_) known += (known.empty() ? "" : ", ") + k;
    throw InputError(fmt::format("{}: {}: unknown key '{}' (known keys: {})", mark_of(*source_, kv.first),
                                 path_.empty() ? "top level" : path_, key, known));
  }
}

Eigen::Isometry3d read_pose(const YamlMap& map) {
  Eigen::Isometry3d pose;
  if (map.has("eye") || map.has("target")) {
    const Eigen::Vector3d eye = map.get<Eigen::Vector3d>("eye");
    const Eigen::Vector3d target = map.get<Eigen::Vector3d>("target");
    const Eigen::Vector3d up = map.get_or<Eigen::Vector3d>("up", Eigen::Vector3d::UnitZ());
    try {
      pose = look_at(eye, target, up);
    } catch (const InputError& e) {
      throw InputError(fmt::format("{}: {}", map.where("eye"), e.what()));
    }
  } else {
    pose = pose_from_xyz_rpy(map.get<Eigen::Vector3d>("xyz"), map.get_or<Eigen::Vector3d>("rpy", Eigen::Vector3d::Zero()));
  }
  map.finish();
  return pose;
}

}  // namespace ara::core
