#pragma once
// The controllers' benchmark: tracking on every path with both laws, the magnet array's
// transitions and faults, and the cost of one control step.
#include <cstdint>

#include <nlohmann/json.hpp>

namespace ara::bench {

/// {"tracking": [...], "magnet": {...}, "step_ns": x}; sensor noise on, seeded.
nlohmann::json bench_control(std::uint64_t seed);

}  // namespace ara::bench
