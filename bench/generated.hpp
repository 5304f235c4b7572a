#pragma once
// Generated steel structures for batches of missions (`ara mission --generated SEED`, `--batch N`):
// the paper's experiment varied. Documented in docs/mission.md ("Generated structures").
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ara/world/world.hpp"

namespace ara::bench {

/// One structure, the same for the same seed: a floor plate (1.0-1.6 m long, 0.5-0.9 m wide, turned
/// by a random yaw about the vertical), a wall plate at its far end (0.5-0.8 m tall, 0.7-1.0 m wide,
/// leaning 0-10 deg either way from vertical, 0-3 cm past the floor's end), corrosion on both (10-40 %
/// of each face), an ArUco marker on the floor near the start, and on a floor wider than 0.75 m a bolt
/// group by one side edge, outside the robot's lane and its turning disc.
world::World generated_world(std::uint64_t seed);

/// The statistics of a batch of mission reports (report.json objects): how many completed, fell,
/// got stuck or were aborted, each failure's reason counted, the medians of coverage and defect IoU
/// over visited members, jumps attempted and succeeded, the median real-time factor, and the runs.
nlohmann::json batch_summary(const std::vector<nlohmann::json>& reports);
/// batch_summary as a few lines for a person.
std::string batch_text(const nlohmann::json& summary);

}  // namespace ara::bench
