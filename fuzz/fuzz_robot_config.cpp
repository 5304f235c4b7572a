// Robot facts (config/robot.yaml, ara perceive --robot, the simulation): every field.
#include "ara/core/robot_facts.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  ara::fuzz::parse_or_reject([&] {
    const ara::core::RobotFacts facts = ara::core::parse_robot_facts(ara::fuzz::text_of(data, size), "fuzz.yaml");
    ara::fuzz::require(facts.T_base_camera.matrix().allFinite(), "an accepted camera mount is finite");
    ara::fuzz::require(facts.total_mass_kg() > 0 && facts.magnet_force_n(0.0) > 0, "accepted facts are physical");
  });
  return 0;
}
