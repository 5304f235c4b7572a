#include "ara/core/params.hpp"

#include <cmath>

#include <fmt/format.h>

#include "ara/core/config.hpp"
#include "ara/core/error.hpp"
#include "ara/core/pose.hpp"

namespace ara::core {
namespace {

// The text the writer and the table give a value (numbers in their shortest round-trip form).
std::string param_text(double v) {
  if (std::isnan(v)) return ".nan";
  if (std::isinf(v)) return v > 0 ? ".inf" : "-.inf";
  if (v == 0.0) return "0";  // also -0 (from an rpy, say)
  return fmt::format("{}", v);  // the shortest text that reads back to the same double
}

std::string param_text(const std::vector<double>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + param_text(v[i]);
  return s + "]";
}

std::string param_text(const Eigen::Isometry3d& v) {
  const Eigen::Vector3d xyz = v.translation();
  const Eigen::Vector3d rpy = rpy_from_rotation(v.rotation());
  return fmt::format("{{xyz: {}, rpy: {}}}", param_text(std::vector<double>(xyz.data(), xyz.data() + 3)),
                     param_text(std::vector<double>(rpy.data(), rpy.data() + 3)));
}

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}
}  // namespace

// ---- reader

ParamReader::ParamReader(const YamlMap& map) { maps_.push_back(map); }
ParamReader::~ParamReader() = default;

const YamlMap& ParamReader::top() const { return maps_.back(); }

void ParamReader::finish() { maps_.front().finish(); }

bool ParamReader::begin_group(const char* key, const char*) {
  if (!top().has(key)) return false;
  maps_.push_back(top().map(key));
  return true;
}

void ParamReader::end_group() {
  top().finish();
  maps_.pop_back();
}

void ParamReader::value(const char* key, double& v, const ParamMeta&) { top().read(key, v); }
void ParamReader::value(const char* key, int& v, const ParamMeta&) { top().read(key, v); }
void ParamReader::value(const char* key, std::uint64_t& v, const ParamMeta&) { top().read(key, v); }
void ParamReader::value(const char* key, bool& v, const ParamMeta&) { top().read(key, v); }
void ParamReader::value(const char* key, std::string& v, const ParamMeta&) { top().read(key, v); }

void ParamReader::value(const char* key, std::vector<double>& v, const ParamMeta& m) {
  if (!top().has(key)) return;
  std::vector<double> list = top().get<std::vector<double>>(key);
  if (m.size >= 0 && static_cast<int>(list.size()) != m.size)
    throw InputError(fmt::format("{}: expected a list of {} numbers, got {}", top().where(key), m.size, list.size()));
  if (m.integers)
    for (const double x : list)
      if (x != std::round(x) || std::abs(x) > 2147483647.0)
        throw InputError(fmt::format("{}: expected integers, got {}", top().where(key), param_text(x)));
  v = std::move(list);
}

void ParamReader::value(const char* key, Eigen::Isometry3d& v, const ParamMeta&) {
  if (top().has(key)) v = read_pose(top().map(key));
}

// ---- values as text

void ParamTextVisitor::value(const char* key, double& v, const ParamMeta& m) { put(key, param_text(v), m); }
void ParamTextVisitor::value(const char* key, int& v, const ParamMeta& m) { put(key, std::to_string(v), m); }
void ParamTextVisitor::value(const char* key, std::uint64_t& v, const ParamMeta& m) { put(key, std::to_string(v), m); }
void ParamTextVisitor::value(const char* key, bool& v, const ParamMeta& m) { put(key, v ? "true" : "false", m); }
void ParamTextVisitor::value(const char* key, std::string& v, const ParamMeta& m) { put(key, quoted(v), m); }
void ParamTextVisitor::value(const char* key, std::vector<double>& v, const ParamMeta& m) { put(key, param_text(v), m); }
void ParamTextVisitor::value(const char* key, Eigen::Isometry3d& v, const ParamMeta& m) { put(key, param_text(v), m); }

// ---- writer

bool ParamWriter::begin_group(const char* key, const char* doc) {
  text_.append(2 * static_cast<std::size_t>(depth_), ' ').append(key).append(":");
  if (doc && *doc) text_.append("  # ").append(doc);
  text_.append("\n");
  ++depth_;
  return true;
}

void ParamWriter::end_group() { --depth_; }

void ParamWriter::put(const char* key, const std::string& value, const ParamMeta& m) {
  std::string s(2 * static_cast<std::size_t>(depth_), ' ');
  s.append(key).append(": ").append(value);
  const bool unit = m.unit && *m.unit, doc = m.doc && *m.doc;
  if (unit || doc) {
    if (s.size() < 40) s.resize(40, ' ');
    s.append("  #");
    if (unit) s.append(" [").append(m.unit).append("]");
    if (doc) s.append(" ").append(m.doc);
  }
  text_.append(s).append("\n");
}

// ---- table

bool ParamTable::begin_group(const char* key, const char*) {
  path_.emplace_back(key);
  return true;
}

void ParamTable::end_group() { path_.pop_back(); }

void ParamTable::put(const char* key, const std::string& value, const ParamMeta& m) {
  std::string k;
  for (const auto& p : path_) k += p + ".";
  rows_.push_back({k + key, value, m.unit ? m.unit : "", m.doc ? m.doc : ""});
}

}  // namespace ara::core
