// ara config print: every knob of the robot with its value, default and unit.
#include <algorithm>
#include <memory>

#include <fmt/format.h>

#include "ara/core/error.hpp"
#include "cli.hpp"

namespace ara::app {
namespace {

// The rows of `section` (all when empty): the configuration's, then the robot's facts.
std::vector<core::ParamTable::Row> rows_of(const Config& c, const core::RobotFacts& facts, const std::string& section) {
  core::ParamTable t;
  t.section("", c);
  t.section("robot", facts);
  std::vector<core::ParamTable::Row> rows;
  for (auto r : t.rows()) {
    if (!r.key.empty() && r.key[0] == '.') r.key.erase(0, 1);  // the empty root's "."
    if (section.empty() || r.key.rfind(section + ".", 0) == 0) rows.push_back(std::move(r));
  }
  return rows;
}

}  // namespace

void add_config_verb(CLI::App& app, Output& out, std::function<void()>& run) {
  CLI::App* cmd = app.add_subcommand("config", "the robot's parameters");
  cmd->require_subcommand(1);
  struct Args {
    std::string section;
    bool yaml = false;
    DataFile robot{kRobotFacts};
  };
  auto a = std::make_shared<Args>();
  CLI::App* print = cmd->add_subcommand("print", "every parameter of a section (or all): value, default when it differs, unit, meaning");
  print->add_option("section", a->section, "one of " + fmt::format("{}", fmt::join(Config::sections(), ", ")) + ", robot");
  add_data_option(*print, "--robot", a->robot, "the robot's facts, listed as the section robot");
  print->add_flag("--yaml", a->yaml, "as YAML, the way the shipped config/SECTION.yaml is written");
  print->callback([a, &out, &run] {
    run = [a, &out] {
      const auto& names = Config::sections();
      const bool robot = a->section.empty() || a->section == "robot";
      if (!robot && std::find(names.begin(), names.end(), a->section) == names.end())
        throw core::InputError(fmt::format("config print: no section '{}' (sections: {}, robot)", a->section, fmt::join(names, ", ")));
      const Config& c = config();
      const core::RobotFacts facts = robot ? core::load_robot_facts(a->robot.path()) : core::RobotFacts{};
      if (a->yaml) {
        std::string text;
        for (const auto& s : names)
          if (a->section.empty() || s == a->section) text += (text.empty() ? "" : "\n") + config_yaml(c, s);
        if (robot) {
          core::ParamWriter w;
          w.section("robot", "the robot's facts (config/robot.yaml, which --robot replaces)", facts);
          text += (text.empty() ? "" : "\n") + w.text();
        }
        std::fputs(text.c_str(), stdout);
        return;
      }
      const auto rows = rows_of(c, facts, a->section);
      const auto defaults = rows_of(Config{}, core::RobotFacts{}, a->section);
      nlohmann::json list = nlohmann::json::array();
      std::size_t width = 0;
      for (const auto& r : rows) width = std::min<std::size_t>(std::max(width, r.key.size() + r.value.size() + 3), 56);
      std::string human;
      for (std::size_t i = 0; i < rows.size(); ++i) {
        const auto& r = rows[i];
        const std::string& d = defaults[i].value;
        list.push_back({{"key", r.key}, {"value", r.value}, {"default", d}, {"unit", r.unit}, {"doc", r.doc}});
        std::string line = fmt::format("{} = {}", r.key, r.value);
        line.resize(std::max(line.size(), width), ' ');
        if (!r.unit.empty()) line += " [" + r.unit + "]";
        if (r.value != d) line += " (default " + d + ")";
        if (!r.doc.empty()) line += "  " + r.doc;
        human += line + "\n";
      }
      if (out.json)
        out.emit({{"status", "ok"}, {"parameters", list}}, human);
      else
        std::fputs(human.c_str(), stdout);  // a listing, for grep and less
    };
  });
}

}  // namespace ara::app
