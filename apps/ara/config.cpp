#include "config.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "ara/core/config.hpp"
#include "ara/core/data_dir.hpp"
#include "ara/core/error.hpp"

namespace ara::app {
namespace {

// Calls f(section, doc) for the section called `name` (each section is a differently typed struct).
template <class F>
bool with_section(Config& c, const std::string& name, F&& f) {
  bool found = false;
  auto finder = [&](const char* key, auto& field, const char*, const char* doc) {
    if (name == key) {
      f(field, doc);
      found = true;
    }
  };
  c.visit(finder);
  return found;
}

// The sections' names, from Config::visit itself.
std::vector<std::string> section_names() {
  std::vector<std::string> names;
  auto lister = [&](const char* key, auto&, const char*, const char*) { names.emplace_back(key); };
  Config c;
  c.visit(lister);
  return names;
}

}  // namespace

const std::vector<std::string>& Config::sections() {
  static const std::vector<std::string> names = section_names();
  return names;
}

void Config::validate() const {
  const auto check = [](const char* section, const auto& validate) {
    try {
      validate();
    } catch (const core::ParameterError& e) {
      throw core::ParameterError(fmt::format("{}.{}", section, e.what()));
    }
  };
  check("perception", [&] { perception.validate(); });
  check("control.magnet", [&] { control.magnet.validate(); });
  check("control.drive", [&] { control.drive.validate(); });
  check("control.tracking", [&] { control.tracking.validate(); });
  check("control.coverage", [&] { control.coverage.validate(); });
  check("kinematics", [&] { kinematics.ik.validate(); });
  check("planning", [&] { planning.validate(); });
  check("localization", [&] { localization.validate(); });
  check("sim", [&] { sim_params().validate(); });
  check("camera", [&] { camera.validate(); });
}

mission::MissionParams Config::mission_params() const {
  mission::MissionParams p = mission.executive;
  p.perception = perception;
  p.drive = control.drive;
  p.tracking = control.tracking;
  p.jump = planning;
  p.localizer = localization;
  p.camera = camera.intrinsics;
  return p;
}

sim::SimParams Config::sim_params() const {
  sim::SimParams p = sim;
  p.magnet_control = control.magnet;
  p.camera = camera;
  return p;
}

Config load_config(const std::vector<std::string>& files) {
  Config c;
  std::vector<std::string> paths;
  for (const auto& s : Config::sections()) {
    const std::string shipped = "config/" + s + ".yaml";
    std::string path;
    try {
      path = core::data_path(shipped);
    } catch (const core::InputError&) {
      continue;  // not shipped (an embedding program's own data directory): the defaults in code
    }
    paths.push_back(path);
  }
  paths.insert(paths.end(), files.begin(), files.end());
  for (const auto& path : paths) {
    const core::YamlMap root = core::YamlMap::load_file(path);
    if (root.has("perception")) perception::reject_footprint_keys(root.map("perception"));
    for (const auto& s : Config::sections())
      if (root.has(s)) with_section(c, s, [&](auto& section, const char*) { core::read_params(root.map(s), section); });
    root.finish();
  }
  try {
    c.validate();
  } catch (const core::ParameterError& e) {
    throw core::InputError(fmt::format("configuration ({}): {}", files.empty() ? "the shipped config/*.yaml" : fmt::format("{}", fmt::join(files, ", ")),
                                       e.what()));
  }
  return c;
}

std::string config_yaml(const Config& config, const std::string& section) {
  Config copy = config;
  core::ParamWriter w;
  std::string header = fmt::format(
      "# The {} section of ara's configuration: written by `ara config print {} --yaml` from the defaults in code\n"
      "# (a test keeps them equal). Every key is optional; override any in a file given to a verb's --config.\n",
      section, section);
  if (!with_section(copy, section, [&](auto& s, const char* doc) { w.section(section.c_str(), doc, s); }))
    throw core::InputError(fmt::format("no section '{}' (sections: {})", section, fmt::join(Config::sections(), ", ")));
  return header + w.text();
}

void add_config_option(CLI::App& cmd, std::vector<std::string>& files) {
  cmd.add_option("--config", files,
                 "parameters over the shipped config/*.yaml: a YAML file with any of the sections of `ara config print` "
                 "(repeatable; later files win)")
      ->check(CLI::ExistingFile)
      ->type_name("FILE");
}

}  // namespace ara::app
