#include "ara/planning/jump_sequence.hpp"

#include <algorithm>
#include <deque>
#include <map>
#include <tuple>

namespace ara::planning {

const char* to_string(JumpPhase p) {
  static const char* names[] = {"mobile",   "securing_standing", "to_convenient", "planning",   "to_target", "approaching",
                                "confirming_contact", "securing_landing", "releasing_standing", "following", "securing_follower",
                                "to_mobile", "retreating", "done", "aborted", "holding"};
  return names[static_cast<int>(p)];
}
const char* to_string(Magnet m) {
  static const char* names[] = {"untouched", "touching", "touched", "releasing"};
  return names[static_cast<int>(m)];
}
const char* to_string(JumpEvent e) {
  static const char* names[] = {"start", "standing_confirmed", "landing_confirmed", "motion_done", "plan_ok", "plan_failed",
                                "ik_failed", "contact_confirmed", "contact_not_confirmed", "standing_disagree", "landing_disagree",
                                "timeout"};
  return names[static_cast<int>(e)];
}

bool JumpState::operator==(const JumpState& o) const {
  return phase == o.phase && standing == o.standing && landing == o.landing && same_surface == o.same_surface &&
         retries == o.retries && fault == o.fault;
}

bool JumpSequence::safe(const JumpState& s) {
  return s.standing == Magnet::touched || s.landing == Magnet::touched || s.same_surface;
}

namespace {
// Stop where we are, both magnets as they are (a faulted array holds its gap), and report.
void hold(JumpState& s, const char* why) {
  s.phase = JumpPhase::holding;
  s.report = why;
}
}  // namespace

bool JumpSequence::handle(JumpState& s, JumpEvent e) const {
  using P = JumpPhase;
  using E = JumpEvent;
  if (terminal(s)) return false;
  // A magnet sensor disagreeing: stop, keep everything attached, report (never release).
  if (e == E::standing_disagree || e == E::landing_disagree) {
    if (s.phase == P::mobile) return false;
    s.fault = true;
    if (s.phase == P::securing_standing) {  // nothing lifted yet: stay mobile on the start surface
      s.phase = P::aborted;
      s.report = "standing magnet sensors disagree before the jump";
      return true;
    }
    hold(s, e == E::standing_disagree ? "standing magnet sensors disagree" : "landing magnet sensors disagree");
    return true;
  }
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
        s.same_surface = false;      // the landing foot lifts off now
        s.phase = P::to_convenient;  // guard: the arm moves only with the standing foot held
        return true;
      }
      if (e == E::timeout) {
        s.standing = Magnet::untouched;
        s.phase = P::aborted;
        s.report = "standing magnet did not confirm touched";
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
        s.standing = Magnet::releasing;  // guard: the landing foot is confirmed touched
        s.phase = P::releasing_standing;
        return true;
      }
      if (e == E::timeout) {
        s.landing = Magnet::untouched;  // the standing foot still holds
        retreat_or_hold("landing magnet did not confirm touched");
        return true;
      }
      return false;
    case P::releasing_standing:
      if (e == E::standing_confirmed) {
        s.standing = Magnet::untouched;
        s.phase = P::following;
        return true;
      }
      if (e == E::timeout) {
        hold(s, "the standing magnet did not confirm released");
        return true;
      }
      return false;
    case P::following:
      if (e == E::motion_done) {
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
        s.standing = Magnet::touched;
        s.same_surface = true;  // both feet on the new surface
        s.standing = Magnet::releasing;
        s.landing = Magnet::releasing;
        s.phase = P::to_mobile;
        return true;
      }
      if (e == E::timeout) {
        s.standing = Magnet::untouched;
        hold(s, "the follower's magnet did not confirm touched");
        return true;
      }
      return false;
    case P::to_mobile:
      if (e == E::standing_confirmed && s.standing == Magnet::releasing) {
        s.standing = Magnet::untouched;
      } else if (e == E::landing_confirmed && s.landing == Magnet::releasing) {
        s.landing = Magnet::untouched;
      } else if (e == E::timeout) {
        hold(s, "magnets did not confirm untouched (both feet on the new surface)");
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
    case P::done:
    case P::aborted:
    case P::holding:
      return false;
  }
  return false;
}

ExplorationResult explore(const JumpSequence& seq) {
  using Key = std::tuple<int, int, int, bool, int, bool>;
  auto key = [](const JumpState& s) {
    return Key{static_cast<int>(s.phase), static_cast<int>(s.standing), static_cast<int>(s.landing), s.same_surface, s.retries, s.fault};
  };
  ExplorationResult r;
  std::map<Key, std::size_t> index;
  std::vector<JumpState> states;
  std::vector<std::vector<std::size_t>> successors;
  std::deque<std::size_t> queue;
  states.push_back(JumpState{});
  successors.emplace_back();
  index[key(states[0])] = 0;
  queue.push_back(0);
  auto released = [](Magnet before, Magnet after) { return before != Magnet::releasing && after == Magnet::releasing; };
  while (!queue.empty()) {
    const std::size_t i = queue.front();
    queue.pop_front();
    for (int ev = 0; ev < kJumpEvents; ++ev) {
      JumpState next = states[i];
      const JumpEvent e = static_cast<JumpEvent>(ev);
      if (!seq.handle(next, e)) continue;
      ++r.transitions;
      const JumpState& before = states[i];
      const std::string where = std::string(to_string(before.phase)) + " --" + to_string(e) + "--> " + to_string(next.phase);
      if (!JumpSequence::safe(next)) r.violations.push_back("unsafe after " + where);
      const bool failure = e == JumpEvent::plan_failed || e == JumpEvent::ik_failed || e == JumpEvent::contact_not_confirmed ||
                           e == JumpEvent::standing_disagree || e == JumpEvent::landing_disagree || e == JumpEvent::timeout;
      if (released(before.standing, next.standing) && !(next.landing == Magnet::touched || next.same_surface))
        r.violations.push_back("standing foot released without the landing foot attached: " + where);
      if (released(before.landing, next.landing) && !(next.standing == Magnet::touched || next.same_surface))
        r.violations.push_back("landing foot released without the standing foot attached: " + where);
      if (failure && (released(before.standing, next.standing) || released(before.landing, next.landing)))
        r.violations.push_back("a failure led to a release: " + where);
      const Key k = key(next);
      auto it = index.find(k);
      std::size_t j;
      if (it == index.end()) {
        j = states.size();
        index[k] = j;
        states.push_back(next);
        successors.emplace_back();
        queue.push_back(j);
      } else {
        j = it->second;
      }
      successors[i].push_back(j);
    }
  }
  r.states = states.size();
  for (const auto& s : states) r.reaches_done = r.reaches_done || s.phase == JumpPhase::done;
  // Every reachable state can still reach a terminal state (no trap without a way out).
  std::vector<bool> can_end(states.size(), false);
  for (std::size_t i = 0; i < states.size(); ++i) can_end[i] = JumpSequence::terminal(states[i]);
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t i = 0; i < states.size(); ++i) {
      if (can_end[i]) continue;
      for (const auto j : successors[i])
        if (can_end[j]) {
          can_end[i] = changed = true;
          break;
        }
    }
  }
  r.always_terminates = std::all_of(can_end.begin(), can_end.end(), [](bool b) { return b; });
  return r;
}

}  // namespace ara::planning
