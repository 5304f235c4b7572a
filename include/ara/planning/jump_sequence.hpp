#pragma once
// The inch-worm jump as the paper performs it (Fig. 9 and 14), as an explicit state machine with
// guards, the world's failures (grip lost, slip, power, sensors disagreeing) as events, and an
// exhaustive check of its safety invariant (docs/jump_sequence.md): at every reachable state a foot
// is held by a magnet confirmed touched by both its sensors, or both feet stand on one surface with
// both arrays confirmed at most at the untouched gap, or the robot is in fault_hold with both
// magnets commanded touched; no failure ever commands a magnet towards untouched.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace ara::planning {

enum class JumpPhase {
  mobile,                // both feet on the start surface, magnets untouched
  securing_standing,     // standing foot's magnet commanded to touched
  to_convenient,         // arm moving to P_conv (standing foot held)
  planning,              // planning the landing foot's path
  to_target,             // following the plan
  approaching,           // the straight approach along the target's normal
  confirming_contact,    // landing foot at the target: is it in contact?
  securing_landing,      // landing foot's magnet commanded to touched
  releasing_standing,    // the standing foot's magnet released (landing foot confirmed)
  following,             // the former standing foot moves to its place on the new surface
  securing_follower,     // its magnet commanded to touched on the new surface
  to_mobile,             // both feet on the new surface: both magnets to untouched
  retreating,            // landing foot back to P_conv after a failure (standing foot held)
  done,                  // mobile on the new surface
  holding,               // gave up (no plan, an arm motion failed): stopped, held by a confirmed foot, reporting
  fault_hold,            // a magnet or the world failed: arm stopped, both magnets commanded touched, reporting
};
const char* to_string(JumpPhase phase);

/// A magnet array as commanded: at the untouched gap, on its way to touched (not yet confirmed),
/// touched (confirmed when it got there), or on its way back to untouched.
enum class Magnet { untouched, touching, touched, releasing };
const char* to_string(Magnet magnet);

enum class JumpEvent {
  start,
  standing_confirmed,   // both standing sensors read the commanded mode (touching: contact; releasing: the gap)
  landing_confirmed,    // likewise for the landing foot
  motion_done,
  plan_ok,
  plan_failed,
  ik_failed,
  contact_confirmed,    // both landing sensors read the untouched gap: the sole is on the target
  contact_not_confirmed,
  standing_disagree,    // the standing foot's two sensors, which agreed, now disagree
  landing_disagree,
  timeout,
  standing_grip_lost,   // the standing foot, at contact, loses adhesion: off the steel
  landing_grip_lost,
  standing_slip,        // the standing foot slides on its surface (the sensors still read their gap)
  landing_slip,
  power_lost,           // motors and sensors unpowered: the self-locking screws hold every array where it is
  power_restored,
};
const char* to_string(JumpEvent event);
inline constexpr int kJumpEvents = 18;
/// Every event but the jump's own progress (start, the confirmations, motion_done, plan_ok,
/// contact_confirmed): on these no magnet may be commanded towards untouched.
bool failure(JumpEvent event);

/// What one of an array's two distance sensors reads: no steel in range, the untouched gap (1 mm),
/// contact (0 mm).
enum class Reading { far, gap, contact };
const char* to_string(Reading reading);

/// A foot's contact with steel as it physically is (the sensors report it only while powered).
struct FootContact {
  Reading sensor_a = Reading::gap, sensor_b = Reading::gap;
  bool slipped = false;  // slid on its surface since its magnet last confirmed touched
};

struct JumpState {
  JumpPhase phase = JumpPhase::mobile;
  Magnet standing = Magnet::untouched;  // the foot that stands at the start
  Magnet landing = Magnet::untouched;   // the foot that jumps
  FootContact standing_contact, landing_contact;
  bool powered = true;                  // motors and sensors
  bool same_surface = true;             // both feet on one surface (start or target)
  int retries = 0;                      // re-plans after failures so far
  std::string report;                   // why it stopped, when it did
};
/// Every modelled field but the report, e.g. "to_target{standing touched [contact contact],
/// landing untouched [far far], powered, apart, retries 0}": names states in violations.
std::string to_string(const JumpState& state);

class JumpSequence {
 public:
  explicit JumpSequence(int max_retries = 2) : max_retries_(max_retries) {}
  /// Applies one event; returns false (state unchanged) when the event does not apply in this
  /// state. Guards: the arm moves only with the standing foot held; a foot is released only with
  /// the other held. Any failure of a magnet or of the world leads to fault_hold.
  bool handle(JumpState& state, JumpEvent event) const;
  /// Where the jump stops (the world's events still apply in the two holds).
  static bool terminal(const JumpState& s) {
    return s.phase == JumpPhase::done || s.phase == JumpPhase::holding || s.phase == JumpPhase::fault_hold;
  }
  /// Held by this foot: its magnet touched, both sensors read contact (powered), and it has not slipped.
  static bool held(const FootContact& contact, Magnet magnet, bool powered);
  /// Both feet on one surface, each with both sensors agreeing on the gap or on contact, neither slipped.
  static bool held_mobile(const JumpState& s);
  /// The invariant: a foot held, or held mobile, or fault_hold with both magnets commanded touched.
  static bool safe(const JumpState& s);

 private:
  int max_retries_;
};

/// A transition function in JumpSequence::handle's form; the tests check broken ones.
using JumpStep = std::function<bool(JumpState&, JumpEvent)>;

struct ExplorationResult {
  std::size_t states = 0, transitions = 0;
  std::size_t depth = 0;                // the most events on a shortest path from the start to a state
  std::vector<std::string> violations;  // empty when every check holds; each names the state and event
  bool reaches_done = false;            // done is reachable
  bool always_reaches_hold = false;     // from every reachable state done, holding or fault_hold is reachable
};

/// Breadth-first over every state reachable from the initial one under every event in every order
/// (the reachable graph is finite, so this covers event orders of any length). After every
/// transition: the invariant, fault_hold only with both magnets commanded touched, and no failure
/// event commanding a magnet towards untouched (to untouched or releasing); then that a hold is
/// reachable from every state.
ExplorationResult explore(const JumpStep& step);
ExplorationResult explore(const JumpSequence& sequence);

}  // namespace ara::planning
