#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "ara/core/error.hpp"
#include "ara/core/pose.hpp"

using namespace ara::core;

TEST(Pose, ParsesSevenNumbersAndNormalisesTheQuaternion) {
  // Quaternion (0, 0, 2, 2) normalises to a 90 degree turn about z.
  const Eigen::Isometry3d T = parse_pose("1 2 3 0 0 2 2");
  EXPECT_TRUE(T.translation().isApprox(Eigen::Vector3d(1, 2, 3)));
  EXPECT_NEAR((T.linear() * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), 0.0, 1e-12);
  EXPECT_NEAR(std::abs(T.linear().determinant() - 1.0), 0.0, 1e-12);
}

// Found by fuzz/fuzz_pose (docs/fuzzing.md): the quaternion's norm overflowed and the pose came out
// as the identity rotation.
TEST(Pose, HugeQuaternionsKeepTheirRotation) {
  const Eigen::Isometry3d T = parse_pose("1 2 3 1e308 0 2 2");  // a half turn about x
  EXPECT_TRUE(T.linear().isApprox(Eigen::Vector3d(1, -1, -1).asDiagonal().toDenseMatrix(), 1e-12)) << T.linear();
  EXPECT_THROW(parse_pose("0 0 0 1e-300 0 0 0"), InputError);  // still a zero norm
}

TEST(Pose, AcceptsCommasAndExponents) {
  const Eigen::Isometry3d T = parse_pose("1e-3, -2.5,3 ,0,0,0,1");
  EXPECT_NEAR(T.translation().x(), 1e-3, 1e-15);
  EXPECT_NEAR(T.translation().y(), -2.5, 1e-15);
}

TEST(Pose, RejectsBadStringsNamingTheProblem) {
  auto message = [](const std::string& text) {
    try {
      parse_pose(text);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("1 2 3 0 0 0").find("got 6"), std::string::npos);
  EXPECT_NE(message("1 2 3 0 0 0 1 5").find("got 8"), std::string::npos);
  EXPECT_NE(message("1 2 abc 0 0 0 1").find("z is not a number: 'abc'"), std::string::npos);
  EXPECT_NE(message("nan 2 3 0 0 0 1").find("x is not finite"), std::string::npos);
  EXPECT_NE(message("1 2 3 0 0 inf 1").find("qz is not finite"), std::string::npos);
  EXPECT_NE(message("1 2 3 0 0 0 0").find("zero norm"), std::string::npos);
  EXPECT_NE(message("").find("got 0"), std::string::npos);
}

TEST(Pose, RpyIsFixedAxisXYZAndRoundTrips) {
  // Fixed-axis X-Y-Z: roll about x first, then pitch about the fixed y, then yaw about the fixed z.
  const Eigen::Isometry3d T = pose_from_xyz_rpy({0, 0, 0}, {std::numbers::pi / 2, 0, std::numbers::pi / 2});
  // Roll 90 maps y to z; yaw 90 then leaves z alone: so y -> z. And x -> (yaw) y.
  EXPECT_NEAR((T.linear() * Eigen::Vector3d::UnitY() - Eigen::Vector3d::UnitZ()).norm(), 0, 1e-12);
  EXPECT_NEAR((T.linear() * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), 0, 1e-12);
  std::mt19937_64 rng(42);
  SCOPED_TRACE("seed 42");
  std::uniform_real_distribution<double> a(-3.1, 3.1), p(-1.5, 1.5);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d rpy(a(rng), p(rng), a(rng));
    const Eigen::Vector3d back = rpy_from_rotation(pose_from_xyz_rpy({0, 0, 0}, rpy).linear());
    EXPECT_NEAR((back - rpy).norm(), 0, 1e-9);
  }
}

TEST(Pose, To7RoundTrips) {
  std::mt19937_64 rng(7);
  SCOPED_TRACE("seed 7");
  std::normal_distribution<double> n;
  for (int i = 0; i < 100; ++i) {
    const Eigen::Isometry3d T = pose_from_xyz_quat({n(rng), n(rng), n(rng)}, {n(rng), n(rng), n(rng), n(rng)});
    const auto v = to_7(T);
    EXPECT_GE(v[6], 0.0);
    const Eigen::Isometry3d back = pose_from_7(std::vector<double>(v.data(), v.data() + 7));
    EXPECT_TRUE(back.isApprox(T, 1e-12));
  }
}

TEST(Pose, LookAtPointsTheOpticalAxisAtTheTarget) {
  const Eigen::Isometry3d T = look_at({0, 0, 1}, {1, 0, 0}, {0, 0, 1});
  const Eigen::Vector3d z = T.linear().col(2);
  EXPECT_NEAR((z - Eigen::Vector3d(1, 0, -1).normalized()).norm(), 0, 1e-12);
  // Optical y points down: the world's up is -y in the image.
  EXPECT_LT(T.linear().col(1).z(), 0.0);
  EXPECT_NEAR(std::abs(T.linear().determinant() - 1.0), 0, 1e-12);
  EXPECT_THROW(look_at({0, 0, 1}, {0, 0, 1}, {0, 0, 1}), InputError);
  EXPECT_THROW(look_at({0, 0, 1}, {0, 0, 0}, {0, 0, 1}), InputError);
}
