#pragma once
// Jump planning: ours against plain OMPL RRT-Connect, without and with OMPL's simplifyMax, on the
// same feasible queries.
#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "ara/planning/collision.hpp"
#include "ara/world/world.hpp"

namespace ara::bench {

struct JumpBenchOptions {
  int count = 100;
  std::uint64_t seed = 1;
  std::string urdf;  // the robot model (URDF)
};

/// Feasible queries over four scene types (floor to a perpendicular wall, floor to a plate 7 cm
/// lower, across a gap, wall to floor), each solved by every `JumpPlanner`: {"ours": {...}, "plain": {...},
/// "plain_simplify_max": {...}} with success, validity at 0.005 rad, time and path length.
nlohmann::json bench_jump(const JumpBenchOptions& options);

}  // namespace ara::bench
