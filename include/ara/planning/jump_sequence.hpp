#pragma once
// The inch-worm jump as the paper performs it (Fig. 9 and 14), as an explicit state machine with
// guards, and an exhaustive check of its safety invariant: at every instant the robot is held by a
// foot whose magnet is confirmed touched, except with both feet on one surface (the mobile
// configuration); no foot is released before the other is confirmed attached.
#include <cstdint>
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
  aborted,               // gave up before lifting a foot: mobile on the start surface
  holding,               // stopped, held attached, reporting
};
const char* to_string(JumpPhase phase);

enum class Magnet { untouched, touching, touched, releasing };
const char* to_string(Magnet magnet);

enum class JumpEvent {
  start,
  standing_confirmed,   // standing foot's magnet reports touched (or, when releasing, released)
  landing_confirmed,    // likewise for the landing foot
  motion_done,
  plan_ok,
  plan_failed,
  ik_failed,
  contact_confirmed,
  contact_not_confirmed,
  standing_disagree,    // the standing foot's two magnet sensors disagree
  landing_disagree,
  timeout,
};
const char* to_string(JumpEvent event);
inline constexpr int kJumpEvents = 12;

struct JumpState {
  JumpPhase phase = JumpPhase::mobile;
  Magnet standing = Magnet::untouched;  // the foot that stands at the start
  Magnet landing = Magnet::untouched;   // the foot that jumps
  bool same_surface = true;             // both feet on one surface (start or target)
  int retries = 0;                      // re-plans after failures so far
  bool fault = false;                   // a magnet sensor fault was reported
  std::string report;                   // why it stopped, when it did
  bool operator==(const JumpState& o) const;
};

class JumpSequence {
 public:
  explicit JumpSequence(int max_retries = 2) : max_retries_(max_retries) {}
  /// Applies one event; returns false (state unchanged) when the event does not apply in this
  /// phase. Guards: the arm moves only with the standing foot confirmed touched; a foot is
  /// released only with the other confirmed touched, or both on one surface.
  bool handle(JumpState& state, JumpEvent event) const;
  static bool terminal(const JumpState& s) {
    return s.phase == JumpPhase::done || s.phase == JumpPhase::aborted || s.phase == JumpPhase::holding;
  }
  /// The invariant: held by a confirmed-touched foot, or both feet on one surface.
  static bool safe(const JumpState& s);

 private:
  int max_retries_;
};

struct ExplorationResult {
  std::size_t states = 0, transitions = 0;
  std::vector<std::string> violations;  // empty when the invariant holds everywhere
  bool reaches_done = false;            // the failure-free sequence completes
  bool always_terminates = false;       // from every reachable state a terminal state is reachable
};

/// Every ordering of every event, failures included, from the initial state (breadth-first over
/// all reachable states): checks the invariant after every transition, that no release is
/// commanded unless the other foot is confirmed touched (or both share a surface), and that no
/// failure event leads to a release.
ExplorationResult explore(const JumpSequence& sequence);

}  // namespace ara::planning
