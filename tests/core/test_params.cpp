// The one-description-per-struct parameters: reading, writing and the table from one visit().
#include <gtest/gtest.h>

#include "ara/core/config.hpp"
#include "ara/core/error.hpp"
#include "ara/core/params.hpp"
#include "ara/core/pose.hpp"

namespace ara::core {
namespace {

struct Inner {
  double gain = 1.5;
  std::array<int, 3> widths{8, 16, 32};
  template <class V>
  void visit(V& v) {
    ARA_PARAM(v, gain, "1/s", "a gain");
    ARA_PARAM(v, widths, "", "channel counts");
  }
};

struct Outer {
  int count = 3;
  std::uint64_t seed = 7;
  bool on = true;
  std::string name = "steel \"S355\"";
  double tiny = 1e-6;
  Eigen::Matrix<double, 6, 1> joints = (Eigen::Matrix<double, 6, 1>() << 0.1, -0.2, 0.3, 0, 0, 1).finished();
  Eigen::Isometry3d mount = pose_from_xyz_rpy({0.1, 0, 0.55}, {0, 0.7853981633974483, 0});
  Inner inner;
  template <class V>
  void visit(V& v) {
    ARA_PARAM(v, count, "", "how many");
    ARA_PARAM(v, seed, "", "the seed");
    ARA_PARAM(v, on, "", "a flag");
    ARA_PARAM(v, name, "", "a name");
    ARA_PARAM(v, tiny, "m", "small");
    ARA_PARAM(v, joints, "rad", "six joints");
    ARA_PARAM(v, mount, "", "a pose");
    ARA_PARAM(v, inner, "", "nested");
  }
};

Outer read(const std::string& yaml) {
  Outer o;
  read_params(YamlMap::parse(yaml, "test.yaml"), o);
  return o;
}

std::string message(const std::string& yaml) {
  try {
    read(yaml);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(Params, AbsentKeysKeepTheDefaultsAndPresentOnesOverwrite) {
  const Outer o = read("count: 5\ninner: {gain: 2.5}\n");
  EXPECT_EQ(o.count, 5);
  EXPECT_EQ(o.seed, 7u);
  EXPECT_DOUBLE_EQ(o.inner.gain, 2.5);
  EXPECT_EQ(o.inner.widths[2], 32);
}

TEST(Params, WrittenTextReadsBackToTheSameValues) {
  Outer changed;
  changed.count = -4;
  changed.seed = 18446744073709551615ull;
  changed.on = false;
  changed.tiny = 0.1 + 0.2;  // not a short decimal: the shortest round-trip text must keep every bit
  changed.joints[5] = -1.0 / 3.0;
  changed.mount = pose_from_xyz_rpy({-0.3, 0.2, 0.1}, {0.1, -0.2, 3.0});
  changed.inner.widths = {1, 2, 3};
  ParamWriter w;
  w.section("outer", "the test struct", changed);
  const YamlMap root = YamlMap::parse(w.text(), "written");
  Outer back;
  read_params(root.map("outer"), back);
  EXPECT_EQ(back.count, -4);
  EXPECT_EQ(back.seed, changed.seed);
  EXPECT_FALSE(back.on);
  EXPECT_EQ(back.name, changed.name);
  EXPECT_EQ(back.tiny, changed.tiny);
  EXPECT_EQ(back.joints, changed.joints);
  EXPECT_TRUE(back.mount.isApprox(changed.mount, 1e-12));
  EXPECT_EQ(back.inner.widths, changed.inner.widths);
  EXPECT_NE(w.text().find("# [m] small"), std::string::npos) << w.text();
}

TEST(Params, TheTableListsEveryFieldWithItsPathUnitAndDoc) {
  ParamTable t;
  t.section("outer", Outer{});
  ASSERT_EQ(t.rows().size(), 9u);
  EXPECT_EQ(t.rows()[4].key, "outer.tiny");
  EXPECT_EQ(t.rows()[4].value, "1e-06");
  EXPECT_EQ(t.rows()[4].unit, "m");
  EXPECT_EQ(t.rows()[7].key, "outer.inner.gain");
  EXPECT_EQ(t.rows()[8].value, "[8, 16, 32]");
}

TEST(Params, ErrorsNameTheFileLineAndKey) {
  EXPECT_NE(message("count: 1\ncont: 2\n").find("test.yaml:2:1: top level: unknown key 'cont'"), std::string::npos)
      << message("count: 1\ncont: 2\n");
  EXPECT_NE(message("inner:\n  gian: 1\n").find("inner: unknown key 'gian'"), std::string::npos);
  EXPECT_NE(message("count: 1.5\n").find("count"), std::string::npos);
  EXPECT_NE(message("joints: [1, 2]\n").find("expected a list of 6 numbers, got 2"), std::string::npos);
  EXPECT_NE(message("inner: {widths: [1, 2.5, 3]}\n").find("expected integers, got 2.5"), std::string::npos);
  EXPECT_NE(message("tiny: .nan\n").find("finite"), std::string::npos);
  EXPECT_NE(message("inner: 3\n").find("expected a mapping"), std::string::npos);
  EXPECT_NE(message("mount: {xyz: [0, 0]}\n").find("mount.xyz"), std::string::npos) << message("mount: {xyz: [0, 0]}\n");
}

}  // namespace
}  // namespace ara::core
