// Fault text (ara sim --fault): kind[:foot|:joint][:value][@time].
#include <cmath>

#include "ara/sim/fault.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  ara::fuzz::parse_or_reject([&] {
    const ara::sim::Fault f = ara::sim::parse_fault(ara::fuzz::text_of(data, size));
    ara::fuzz::require(std::isfinite(f.at_s) && f.at_s >= 0, "an accepted fault starts at a finite time >= 0");
    ara::fuzz::require(f.joint >= 0 && f.joint < 6, "an accepted fault names one of the six joints");
    const bool scale = f.kind != ara::sim::FaultKind::joint_lag && f.kind != ara::sim::FaultKind::sensor_stuck;
    ara::fuzz::require(!scale || (f.value >= 0 && f.value <= 1), "an accepted scale is within [0, 1]");
    ara::fuzz::require(f.kind != ara::sim::FaultKind::joint_lag || (std::isfinite(f.value) && f.value > 0),
                       "an accepted lag has a finite time constant > 0");
  });
  return 0;
}
