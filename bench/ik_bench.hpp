#pragma once
// The TRAC-IK benchmark protocol on the ARA arm: ours against KDL's NR_JL on the same targets.
#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

namespace ara::bench {

struct IkBenchOptions {
  int count = 10000;              // random joint vectors within limits
  std::uint64_t seed = 1;
  int attempts = 500;             // ours: IK attempts per query (its bound)
  double time_limit_ms = 5.0;     // KDL with restarts: per query (the TRAC-IK protocol's budget)
  double tolerance = 1e-5;        // m and rad
  std::string urdf;               // the robot model (URDF)
  std::string standing = "a";     // "a": foot A stands (chain A to B), "b": the reversed chain
};

/// {"ours": {"success_rate", "median_us", "mean_us"}, "kdl": {...}, "kdl_restarts": {...}, ...};
/// times include failures.
nlohmann::json bench_ik(const IkBenchOptions& options);

}  // namespace ara::bench
