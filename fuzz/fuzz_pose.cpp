// The command-line poses: the 7 numbers `x y z qx qy qz qw` as the programs' options take them
// (CLI11 through add_pose_option, then pose_from_7) and as one string (parse_pose).
#include <sstream>

#include "ara/core/pose.hpp"
#include "cli.hpp"
#include "fuzz_input.hpp"

namespace {
// An accepted pose is a rigid transform: finite, with an orthonormal right-handed rotation.
void require_rigid(const Eigen::Isometry3d& T) {
  ara::fuzz::require(T.matrix().allFinite(), "an accepted pose is finite");
  ara::fuzz::require((T.linear().transpose() * T.linear() - Eigen::Matrix3d::Identity()).norm() < 1e-9 &&
                         T.linear().determinant() > 0,
                     "an accepted pose's rotation is orthonormal");
}

// The rotation is the one the quaternion (of any scale) describes.
void require_quaternion(const Eigen::Isometry3d& T, const std::vector<double>& v) {
  const Eigen::Vector4d q_in = Eigen::Vector4d(v[3], v[4], v[5], v[6]) / Eigen::Vector4d(v[3], v[4], v[5], v[6]).cwiseAbs().maxCoeff();
  const Eigen::Quaterniond q(T.linear());
  ara::fuzz::require(std::abs(std::abs(q.coeffs().dot(q_in.normalized())) - 1) < 1e-6, "the rotation is the quaternion's");
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = ara::fuzz::text_of(data, size);
  ara::fuzz::parse_or_reject([&] { require_rigid(ara::core::parse_pose(text)); });

  std::vector<std::string> words = {"ara", "--pose"};
  std::istringstream in(text);
  for (std::string w; in >> w;) words.push_back(w);
  std::vector<char*> argv;
  for (auto& w : words) argv.push_back(w.data());
  CLI::App app;
  std::vector<double> values;
  ara::app::add_pose_option(app, "--pose", values, "the pose");
  try {
    app.parse(static_cast<int>(argv.size()), argv.data());
  } catch (const CLI::ParseError&) {
    return 0;  // the program prints the usage error and exits with 2
  }
  ara::fuzz::parse_or_reject([&] {
    const Eigen::Isometry3d T = ara::core::pose_from_7(values);
    require_rigid(T);
    require_quaternion(T, values);
  });
  return 0;
}
