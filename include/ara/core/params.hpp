#pragma once
// One description per parameter struct. A struct lists its fields once, in
//
//   template <class V> void visit(V& v) { ARA_PARAM(v, voxel_leaf, "m", "cube side of the voxel grid"); ... }
//
// and that one list drives YAML reading (strict: the file, line and key in every error), YAML
// writing (the shipped config/*.yaml are this writer's output) and `ara config print`. A field that
// is itself such a struct is a nested mapping. Light on purpose: no yaml-cpp here.
#include <array>
#include <cstdint>
#include <string>
#include <type_traits>
#include <vector>

#include <Eigen/Geometry>

/// Visits `field` under its own name: the YAML key is the member's name, written once.
#define ARA_PARAM(v, field, unit, doc) (v)(#field, field, unit, doc)

namespace ara::core {

class YamlMap;
class ParamVisitor;

template <class T, class = void>
struct has_visit : std::false_type {};
template <class T>
struct has_visit<T, std::void_t<decltype(std::declval<T&>().visit(std::declval<ParamVisitor&>()))>> : std::true_type {};

/// What a field is, for the writer's comments and the printed table.
struct ParamMeta {
  const char* unit = "";  // SI unit, or "" for counts, flags and ratios
  const char* doc = "";
  int size = -1;          // lists: the required length, -1 any
  bool integers = false;  // lists: every item an integer
};

/// Walks a parameter struct. The three walkers (reader, writer, table) implement the few value types.
class ParamVisitor {
 public:
  virtual ~ParamVisitor() = default;

  template <class T>
  void operator()(const char* key, T& field, const char* unit, const char* doc) {
    if constexpr (is_std_array<T>::value || is_eigen_vector<T>::value) {  // before has_visit: Eigen has its own visit()
      constexpr int n = static_cast<int>(fixed_size<T>());
      std::vector<double> list(field.begin(), field.end());
      value(key, list, ParamMeta{unit, doc, n, std::is_integral_v<typename T::value_type>});
      for (int i = 0; i < n; ++i) field[i] = static_cast<typename T::value_type>(list[static_cast<std::size_t>(i)]);
    } else if constexpr (has_visit<T>::value) {
      if (begin_group(key, doc)) {
        field.visit(*this);
        end_group();
      }
    } else {
      value(key, field, ParamMeta{unit, doc});
    }
  }

 protected:
  /// A nested struct under `key`: false skips it (the reader, when the key is absent).
  virtual bool begin_group(const char* key, const char* doc) = 0;
  virtual void end_group() = 0;
  virtual void value(const char* key, double& v, const ParamMeta& m) = 0;
  virtual void value(const char* key, int& v, const ParamMeta& m) = 0;
  virtual void value(const char* key, std::uint64_t& v, const ParamMeta& m) = 0;
  virtual void value(const char* key, bool& v, const ParamMeta& m) = 0;
  virtual void value(const char* key, std::string& v, const ParamMeta& m) = 0;
  virtual void value(const char* key, std::vector<double>& v, const ParamMeta& m) = 0;
  /// Written {xyz: [m], rpy: [rad]}; read as core::read_pose (also {eye, target, up}).
  virtual void value(const char* key, Eigen::Isometry3d& v, const ParamMeta& m) = 0;

 private:
  template <class T>
  struct is_std_array : std::false_type {};
  template <class U, std::size_t N>
  struct is_std_array<std::array<U, N>> : std::true_type {};
  template <class T>
  struct is_eigen_vector : std::false_type {};
  template <int N>
  struct is_eigen_vector<Eigen::Matrix<double, N, 1>> : std::true_type {};
  template <class T>
  static constexpr std::size_t fixed_size() {
    if constexpr (is_std_array<T>::value)
      return std::tuple_size<T>::value;
    else
      return static_cast<std::size_t>(T::RowsAtCompileTime);
  }
};

/// Overwrites the fields whose keys `map` has (every key optional: the struct's values are the
/// defaults); a key that no field has, a value of the wrong type or a list of the wrong length throws
/// InputError with the file, line and key path. Does not validate.
class ParamReader final : public ParamVisitor {
 public:
  explicit ParamReader(const YamlMap& map);
  ~ParamReader() override;
  /// Throws InputError for the first key of the top mapping that no field read.
  void finish();

 protected:
  bool begin_group(const char* key, const char* doc) override;
  void end_group() override;
  void value(const char* key, double& v, const ParamMeta& m) override;
  void value(const char* key, int& v, const ParamMeta& m) override;
  void value(const char* key, std::uint64_t& v, const ParamMeta& m) override;
  void value(const char* key, bool& v, const ParamMeta& m) override;
  void value(const char* key, std::string& v, const ParamMeta& m) override;
  void value(const char* key, std::vector<double>& v, const ParamMeta& m) override;
  void value(const char* key, Eigen::Isometry3d& v, const ParamMeta& m) override;

 private:
  const YamlMap& top() const;
  std::vector<YamlMap> maps_;  // the mapping of each open group, the caller's first
};

/// A walker that sees each value as the text the writer writes (numbers in their shortest
/// round-trip form): the base of ParamWriter and ParamTable.
class ParamTextVisitor : public ParamVisitor {
 protected:
  virtual void put(const char* key, const std::string& value, const ParamMeta& m) = 0;
  void value(const char* key, double& v, const ParamMeta& m) override;
  void value(const char* key, int& v, const ParamMeta& m) override;
  void value(const char* key, std::uint64_t& v, const ParamMeta& m) override;
  void value(const char* key, bool& v, const ParamMeta& m) override;
  void value(const char* key, std::string& v, const ParamMeta& m) override;
  void value(const char* key, std::vector<double>& v, const ParamMeta& m) override;
  void value(const char* key, Eigen::Isometry3d& v, const ParamMeta& m) override;
};

/// YAML text of the fields, one `key: value  # [unit] doc` line each, nested structs indented.
class ParamWriter final : public ParamTextVisitor {
 public:
  /// A top-level section: `key:` and the struct's fields under it.
  template <class P>
  void section(const char* key, const char* doc, P params) {
    (*this)(key, params, "", doc);
  }
  const std::string& text() const { return text_; }

 protected:
  bool begin_group(const char* key, const char* doc) override;
  void end_group() override;
  void put(const char* key, const std::string& value, const ParamMeta& m) override;

 private:
  std::string text_;
  int depth_ = 0;
};

/// Every field as a row: its dotted key path, its value as the writer writes it, unit and doc.
class ParamTable final : public ParamTextVisitor {
 public:
  struct Row {
    std::string key, value, unit, doc;
  };
  template <class P>
  void section(const char* key, P params) {
    (*this)(key, params, "", "");
  }
  const std::vector<Row>& rows() const { return rows_; }

 protected:
  bool begin_group(const char* key, const char* doc) override;
  void end_group() override;
  void put(const char* key, const std::string& value, const ParamMeta& m) override;

 private:
  std::vector<std::string> path_;
  std::vector<Row> rows_;
};

/// Reads `map` over `params` (see ParamReader) and checks that no key was left unread.
template <class P>
void read_params(const YamlMap& map, P& params) {
  ParamReader reader(map);
  params.visit(reader);
  reader.finish();
}

}  // namespace ara::core
