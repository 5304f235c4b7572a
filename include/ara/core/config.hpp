#pragma once
// Strict YAML reading for config and world files: a missing required key, a key nobody reads, or a
// value of the wrong type is an InputError naming the file, line, key path and the offending value.
#include <cstdint>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <yaml-cpp/yaml.h>

#include "ara/core/camera.hpp"
#include "ara/core/polygon.hpp"

namespace ara::core {

/// The whole content of a text file; throws InputError when it is missing or unreadable.
std::string read_text_file(const std::string& path);

/// A YAML mapping whose keys are read through typed accessors. Call finish() after reading: any key
/// that was never asked for is reported as unknown (with the keys that are known), so typos never
/// pass silently.
class YamlMap {
 public:
  /// Reads a file whose top level must be a mapping. Missing, unreadable or malformed files throw.
  static YamlMap load_file(const std::string& path);
  /// Parses YAML text; `source` names it in messages.
  static YamlMap parse(const std::string& text, const std::string& source);

  YamlMap(YAML::Node node, std::shared_ptr<const std::string> source, std::string path);

  bool has(const std::string& key) const;
  /// Required key of type T (double, int, std::uint64_t, bool, std::string, std::vector<double>,
  /// Eigen::Vector2d, Eigen::Vector3d, Polygon2, std::vector<Polygon2>). Numbers must be finite.
  template <class T>
  T get(const std::string& key) const;
  /// Optional key: `fallback` when absent; a present key of the wrong type still throws.
  template <class T>
  T get_or(const std::string& key, const T& fallback) const {
    return has(key) ? get<T>(key) : fallback;
  }
  /// Overwrites `field` with the key's value when the key is present (optional keys with defaults).
  template <class T>
  void read(const std::string& key, T& field) const {
    if (has(key)) field = get<T>(key);
  }
  /// A nested mapping (required).
  YamlMap map(const std::string& key) const;
  /// A sequence of mappings; an absent key gives an empty list when `required` is false.
  std::vector<YamlMap> maps(const std::string& key, bool required = false) const;
  /// Throws InputError for the first key that was never read.
  void finish() const;

  /// "file:line:col: path.key" for messages about a value read from this map.
  std::string where(const std::string& key) const;
  const std::string& path() const { return path_; }

 private:
  // By value: assigning to a YAML::Node would overwrite the node it refers to.
  YAML::Node child(const std::string& key) const;
  std::string key_path(const std::string& key) const;

  YAML::Node node_;
  std::shared_ptr<const std::string> source_;
  std::string path_;
  mutable std::set<std::string> asked_;
};

/// A pose written either as {xyz: [..], rpy: [..]} (rpy fixed-axis X-Y-Z, rad, optional) or, for a
/// camera's optical frame, as {eye: [..], target: [..], up: [..]} (up optional, default +z).
Eigen::Isometry3d read_pose(const YamlMap& map);

}  // namespace ara::core
