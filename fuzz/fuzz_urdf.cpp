// Robot descriptions (models/ara.urdf, --urdf).
#include "ara/kinematics/robot_model.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  ara::fuzz::parse_or_reject([&] {
    const ara::kinematics::RobotModel model = ara::kinematics::parse_robot_model(ara::fuzz::text_of(data, size), "fuzz.urdf");
    // An accepted model is usable: forward kinematics of the zero configuration is finite.
    for (const auto& T : model.link_poses(ara::kinematics::JointVector::Zero()))
      ara::fuzz::require(T.matrix().allFinite(), "link poses of an accepted model are finite");
  });
  return 0;
}
