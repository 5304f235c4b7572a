#include "ara/planning/jump_sequence.hpp"

#include <algorithm>
#include <deque>
#include <map>

#include <fmt/format.h>

namespace ara::planning {

const char* to_string(JumpPhase p) {
  static const char* names[] = {"mobile",   "securing_standing", "to_convenient", "planning",   "to_target", "approaching",
                                "confirming_contact", "securing_landing", "releasing_standing", "following", "securing_follower",
                                "to_mobile", "retreating", "done", "holding", "fault_hold"};
  return names[static_cast<int>(p)];
}
const char* to_string(Magnet m) {
  static const char* names[] = {"untouched", "touching", "touched", "releasing"};
  return names[static_cast<int>(m)];
}
const char* to_string(JumpEvent e) {
  static const char* names[] = {"start", "standing_confirmed", "landing_confirmed", "motion_done", "plan_ok", "plan_failed",
                                "ik_failed", "contact_confirmed", "contact_not_confirmed", "standing_disagree", "landing_disagree",
                                "timeout", "standing_grip_lost", "landing_grip_lost", "standing_slip", "landing_slip",
                                "power_lost", "power_restored"};
  return names[static_cast<int>(e)];
}
const char* to_string(Reading r) {
  static const char* names[] = {"far", "gap", "contact"};
  return names[static_cast<int>(r)];
}

bool failure(JumpEvent e) {
  using E = JumpEvent;
  return !(e == E::start || e == E::standing_confirmed || e == E::landing_confirmed || e == E::motion_done || e == E::plan_ok ||
           e == E::contact_confirmed);
}

std::string to_string(const JumpState& s) {
  auto foot = [](const char* name, Magnet m, const FootContact& c) {
    return fmt::format("{} {} [{} {}{}]", name, to_string(m), to_string(c.sensor_a), to_string(c.sensor_b), c.slipped ? " slipped" : "");
  };
  return fmt::format("{}{{{}, {}, {}, {}, retries {}}}", to_string(s.phase), foot("standing", s.standing, s.standing_contact),
                     foot("landing", s.landing, s.landing_contact), s.powered ? "powered" : "unpowered",
                     s.same_surface ? "one surface" : "apart", s.retries);
}

namespace {
constexpr FootContact lifted{Reading::far, Reading::far, false};    // in the air (or torn off the steel)
constexpr FootContact set_down{Reading::gap, Reading::gap, false};  // the sole on steel, the array at the untouched gap
constexpr FootContact attached{Reading::contact, Reading::contact, false};

bool on_steel(const FootContact& c) { return c.sensor_a != Reading::far; }  // the two read far only together
bool commanded_touched(Magnet m) { return m == Magnet::touching || m == Magnet::touched; }

// The executive gave up with a confirmed foot holding: stop and report.
void hold(JumpState& s, const char* why) {
  s.phase = JumpPhase::holding;
  s.report = why;
}

// A magnet or the world failed: stop the arm and command both magnets touched, never off. A magnet
// stays `touched` only while it still holds; any other is commanded again and awaits confirmation.
void enter_fault_hold(JumpState& s, const char* why) {
  s.report = JumpSequence::terminal(s) ? s.report + "; then " + why : why;
  s.phase = JumpPhase::fault_hold;
  s.standing = JumpSequence::held(s.standing_contact, s.standing, s.powered) ? Magnet::touched : Magnet::touching;
  s.landing = JumpSequence::held(s.landing_contact, s.landing, s.powered) ? Magnet::touched : Magnet::touching;
}

// The world's failures, in every phase of a running jump (mobile and done are the mobile
// controller's). Returns false when `e` is none of them or cannot happen in this state.
bool world_failure(JumpState& s, JumpEvent e) {
  using E = JumpEvent;
  const bool standing = e == E::standing_grip_lost || e == E::standing_slip || e == E::standing_disagree;
  FootContact& c = standing ? s.standing_contact : s.landing_contact;
  switch (e) {
    case E::standing_grip_lost:
    case E::landing_grip_lost:
      if (c.sensor_a != Reading::contact || c.sensor_b != Reading::contact) return false;
      c = lifted;
      enter_fault_hold(s, standing ? "the standing foot lost its grip" : "the landing foot lost its grip");
      return true;
    case E::standing_slip:
    case E::landing_slip:
      if (!on_steel(c) || c.slipped) return false;
      c.slipped = true;
      enter_fault_hold(s, standing ? "the standing foot slipped" : "the landing foot slipped");
      return true;
    case E::standing_disagree:
    case E::landing_disagree:
      // One sensor of a pair that agreed on the gap or on contact reads the other value.
      if (!s.powered || !on_steel(c) || c.sensor_a != c.sensor_b) return false;
      c.sensor_b = c.sensor_a == Reading::contact ? Reading::gap : Reading::contact;
      enter_fault_hold(s, standing ? "standing magnet sensors disagree" : "landing magnet sensors disagree");
      return true;
    case E::power_lost:
      if (!s.powered) return false;
      s.powered = false;  // the screws hold every array where it is; nothing is confirmed any more
      enter_fault_hold(s, "power lost");
      return true;
    case E::power_restored:
      if (s.powered) return false;
      s.powered = true;  // still in fault_hold: the magnets confirm again, a person decides
      return true;
    default:
      return false;
  }
}
}  // namespace

bool JumpSequence::held(const FootContact& c, Magnet m, bool powered) {
  return powered && m == Magnet::touched && c.sensor_a == Reading::contact && c.sensor_b == Reading::contact && !c.slipped;
}

bool JumpSequence::held_mobile(const JumpState& s) {
  auto engaged = [](const FootContact& c) { return on_steel(c) && c.sensor_a == c.sensor_b && !c.slipped; };
  return s.same_surface && s.powered && engaged(s.standing_contact) && engaged(s.landing_contact);
}

bool JumpSequence::safe(const JumpState& s) {
  return held(s.standing_contact, s.standing, s.powered) || held(s.landing_contact, s.landing, s.powered) || held_mobile(s) ||
         (s.phase == JumpPhase::fault_hold && commanded_touched(s.standing) && commanded_touched(s.landing));
}

bool JumpSequence::handle(JumpState& s, JumpEvent e) const {
  using P = JumpPhase;
  using E = JumpEvent;
  if (s.phase == P::done) return false;
  if (s.phase != P::mobile && world_failure(s, e)) return true;
  auto retreat_or_hold = [&](const char* why) {
    if (s.retries < max_retries_) {
      ++s.retries;
      s.phase = P::retreating;
    } else {
      hold(s, why);
    }
  };
  switch (s.phase) {
    case P::mobile:
      if (e != E::start) return false;
      s.standing = Magnet::touching;
      s.phase = P::securing_standing;
      return true;
    case P::securing_standing:
      if (e == E::standing_confirmed) {
        s.standing = Magnet::touched;
        s.standing_contact = attached;
        s.landing_contact = lifted;  // the landing foot lifts off now
        s.same_surface = false;
        s.phase = P::to_convenient;  // guard: the arm moves only with the standing foot held
        return true;
      }
      if (e == E::timeout) {
        enter_fault_hold(s, "standing magnet did not confirm touched");
        return true;
      }
      return false;
    case P::to_convenient:
      if (e == E::motion_done) {
        s.phase = P::planning;
        return true;
      }
      if (e == E::timeout) {
        hold(s, "the move to the convenient pose timed out");
        return true;
      }
      return false;
    case P::planning:
      if (e == E::plan_ok) {
        s.phase = P::to_target;
        return true;
      }
      if (e == E::plan_failed || e == E::ik_failed || e == E::timeout) {
        // Re-plan (from P_conv, where the foot already is) or give up holding.
        if (s.retries < max_retries_) {
          ++s.retries;
          return true;
        }
        hold(s, "no plan to the landing pose");
        return true;
      }
      return false;
    case P::to_target:
      if (e == E::motion_done) {
        s.phase = P::approaching;
        return true;
      }
      if (e == E::timeout) {
        retreat_or_hold("the move to the target timed out");
        return true;
      }
      return false;
    case P::approaching:
      if (e == E::motion_done) {
        s.phase = P::confirming_contact;
        return true;
      }
      if (e == E::timeout) {
        retreat_or_hold("the approach timed out");
        return true;
      }
      return false;
    case P::confirming_contact:
      if (e == E::contact_confirmed) {
        s.landing_contact = set_down;
        s.landing = Magnet::touching;
        s.phase = P::securing_landing;
        return true;
      }
      if (e == E::contact_not_confirmed || e == E::timeout) {
        retreat_or_hold("contact with the target not confirmed");
        return true;
      }
      return false;
    case P::securing_landing:
      if (e == E::landing_confirmed) {
        s.landing = Magnet::touched;
        s.landing_contact = attached;
        s.standing = Magnet::releasing;  // guard: the landing foot is held
        s.phase = P::releasing_standing;
        return true;
      }
      if (e == E::timeout) {  // it may be half attached: never pull it off, hold both
        enter_fault_hold(s, "landing magnet did not confirm touched");
        return true;
      }
      return false;
    case P::releasing_standing:
      if (e == E::standing_confirmed) {
        s.standing = Magnet::untouched;
        s.standing_contact = lifted;  // the follower lifts off
        s.phase = P::following;
        return true;
      }
      if (e == E::timeout) {
        enter_fault_hold(s, "the standing magnet did not confirm released");
        return true;
      }
      return false;
    case P::following:
      if (e == E::motion_done) {
        s.standing_contact = set_down;
        s.standing = Magnet::touching;
        s.phase = P::securing_follower;
        return true;
      }
      if (e == E::timeout || e == E::plan_failed || e == E::ik_failed) {
        hold(s, "the follower's move failed");
        return true;
      }
      return false;
    case P::securing_follower:
      if (e == E::standing_confirmed) {
        s.standing_contact = attached;
        s.same_surface = true;  // both feet on the new surface
        s.standing = Magnet::releasing;
        s.landing = Magnet::releasing;
        s.phase = P::to_mobile;
        return true;
      }
      if (e == E::timeout) {
        enter_fault_hold(s, "the follower's magnet did not confirm touched");
        return true;
      }
      return false;
    case P::to_mobile:
      if (e == E::standing_confirmed && s.standing == Magnet::releasing) {
        s.standing = Magnet::untouched;
        s.standing_contact = set_down;
      } else if (e == E::landing_confirmed && s.landing == Magnet::releasing) {
        s.landing = Magnet::untouched;
        s.landing_contact = set_down;
      } else if (e == E::timeout) {
        enter_fault_hold(s, "magnets did not confirm untouched (both feet on the new surface)");
        return true;
      } else {
        return false;
      }
      if (s.standing == Magnet::untouched && s.landing == Magnet::untouched) s.phase = P::done;
      return true;
    case P::retreating:
      if (e == E::motion_done) {
        s.phase = P::planning;
        return true;
      }
      if (e == E::timeout) {
        hold(s, "the retreat to the convenient pose timed out");
        return true;
      }
      return false;
    case P::fault_hold:
      // A magnet commanded touched reaches contact, where its foot is on steel.
      if ((e == E::standing_confirmed || e == E::landing_confirmed) && s.powered) {
        Magnet& m = e == E::standing_confirmed ? s.standing : s.landing;
        FootContact& c = e == E::standing_confirmed ? s.standing_contact : s.landing_contact;
        if (m != Magnet::touching || !on_steel(c)) return false;
        m = Magnet::touched;
        c = attached;
        return true;
      }
      return false;
    case P::done:
    case P::holding:
      return false;
  }
  return false;
}

ExplorationResult explore(const JumpSequence& sequence) {
  return explore([&sequence](JumpState& s, JumpEvent e) { return sequence.handle(s, e); });
}

ExplorationResult explore(const JumpStep& step) {
  ExplorationResult r;
  std::vector<JumpState> states{JumpState{}};  // in breadth-first order: the queue is the index
  std::vector<std::size_t> depth{0};
  std::vector<std::vector<std::size_t>> predecessors(1);
  std::map<std::string, std::size_t> index{{to_string(states[0]), 0}};
  if (!JumpSequence::safe(states[0])) r.violations.push_back("unsafe initial state " + to_string(states[0]));
  auto lowered = [](Magnet before, Magnet after) { return after != before && (after == Magnet::untouched || after == Magnet::releasing); };
  for (std::size_t i = 0; i < states.size(); ++i) {
    for (int ev = 0; ev < kJumpEvents; ++ev) {
      const JumpEvent e = static_cast<JumpEvent>(ev);
      const JumpState before = states[i];
      JumpState next = before;
      if (!step(next, e)) continue;
      ++r.transitions;
      const std::string key = to_string(next);
      const std::string where = to_string(before) + " --" + to_string(e) + "--> " + key;
      if (!JumpSequence::safe(next))
        r.violations.push_back("unsafe (no foot held by a magnet confirmed by both sensors, not held mobile, not fault_hold with both "
                               "magnets commanded touched): " + where);
      if (next.phase == JumpPhase::fault_hold && !(commanded_touched(next.standing) && commanded_touched(next.landing)))
        r.violations.push_back("fault_hold without both magnets commanded touched: " + where);
      if (failure(e) && lowered(before.standing, next.standing))
        r.violations.push_back(fmt::format("a failure commanded the standing magnet {}: {}", to_string(next.standing), where));
      if (failure(e) && lowered(before.landing, next.landing))
        r.violations.push_back(fmt::format("a failure commanded the landing magnet {}: {}", to_string(next.landing), where));
      auto [it, added] = index.try_emplace(key, states.size());
      if (added) {
        states.push_back(next);
        depth.push_back(depth[i] + 1);
        predecessors.emplace_back();
      }
      predecessors[it->second].push_back(i);
    }
  }
  r.states = states.size();
  r.depth = *std::max_element(depth.begin(), depth.end());
  r.reaches_done = std::any_of(states.begin(), states.end(), [](const JumpState& s) { return s.phase == JumpPhase::done; });
  // Backwards from every hold: the states that can still reach one.
  std::vector<bool> can_hold(states.size(), false);
  std::deque<std::size_t> queue;
  for (std::size_t i = 0; i < states.size(); ++i)
    if (JumpSequence::terminal(states[i])) can_hold[i] = true, queue.push_back(i);
  for (; !queue.empty(); queue.pop_front())
    for (const auto p : predecessors[queue.front()])
      if (!can_hold[p]) can_hold[p] = true, queue.push_back(p);
  for (std::size_t i = 0; i < states.size(); ++i)
    if (!can_hold[i]) r.violations.push_back("no hold (done, holding, fault_hold) reachable from " + to_string(states[i]));
  r.always_reaches_hold = std::all_of(can_hold.begin(), can_hold.end(), [](bool b) { return b; });
  return r;
}

}  // namespace ara::planning
