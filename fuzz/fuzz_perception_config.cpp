// Perception config files (config/perception.yaml, ara perceive --config).
#include "ara/perception/switching.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  ara::fuzz::parse_or_reject([&] { ara::perception::SwitchingParams::parse(ara::fuzz::text_of(data, size), "fuzz.yaml"); });
  return 0;
}
