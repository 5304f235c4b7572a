#include <algorithm>
#include <string>

#include <gtest/gtest.h>

#include "ara/planning/jump_sequence.hpp"

using namespace ara::planning;
using E = JumpEvent;
using P = JumpPhase;

namespace {
// The failure-free jump, event by event (the paper's Fig. 9 and 14).
const JumpEvent kNominal[] = {E::start,       E::standing_confirmed, E::motion_done,        E::plan_ok,          E::motion_done,
                              E::motion_done, E::contact_confirmed,  E::landing_confirmed,  E::standing_confirmed, E::motion_done,
                              E::standing_confirmed, E::standing_confirmed, E::landing_confirmed};

// The state after the first `steps` nominal events, with `then` applied after them.
JumpState after(std::size_t steps, std::initializer_list<JumpEvent> then = {}, int max_retries = 2) {
  const JumpSequence seq(max_retries);
  JumpState s;
  for (std::size_t i = 0; i < steps; ++i) EXPECT_TRUE(seq.handle(s, kNominal[i])) << to_string(kNominal[i]) << " in " << to_string(s);
  for (const JumpEvent e : then) EXPECT_TRUE(seq.handle(s, e)) << to_string(e) << " in " << to_string(s);
  return s;
}

const std::string kUnsafe =
    "unsafe (no foot held by a magnet confirmed by both sensors, not held mobile, not fault_hold with both magnets commanded touched): ";

bool has(const ExplorationResult& r, const std::string& text) {
  return std::any_of(r.violations.begin(), r.violations.end(), [&](const std::string& v) { return v.find(text) != std::string::npos; });
}
}  // namespace

TEST(JumpSequence, NominalJumpFollowsThePapersOrder) {
  const JumpSequence seq;
  JumpState s;
  const JumpPhase expected[] = {P::securing_standing, P::to_convenient, P::planning,  P::to_target,          P::approaching,
                                P::confirming_contact, P::securing_landing, P::releasing_standing, P::following, P::securing_follower,
                                P::to_mobile,         P::to_mobile,     P::done};
  for (std::size_t k = 0; k < std::size(kNominal); ++k) {
    ASSERT_TRUE(seq.handle(s, kNominal[k])) << "step " << k << " " << to_string(kNominal[k]) << " in " << to_string(s);
    EXPECT_EQ(s.phase, expected[k]) << "step " << k;
    EXPECT_TRUE(JumpSequence::safe(s)) << "step " << k;
  }
  EXPECT_EQ(s.standing, Magnet::untouched);
  EXPECT_EQ(s.landing, Magnet::untouched);
  EXPECT_TRUE(s.same_surface);
  EXPECT_TRUE(JumpSequence::held_mobile(s));
  // Who holds in between: the standing foot while the arm moves, the landing foot while the follower does.
  EXPECT_TRUE(JumpSequence::held(after(4).standing_contact, after(4).standing, true));
  const JumpState following = after(9);
  EXPECT_EQ(following.phase, P::following);
  EXPECT_FALSE(JumpSequence::held(following.standing_contact, following.standing, true));
  EXPECT_TRUE(JumpSequence::held(following.landing_contact, following.landing, true));
}

TEST(JumpSequence, GuardsRefuseOutOfOrderEvents) {
  const JumpSequence seq;
  JumpState s;
  EXPECT_FALSE(seq.handle(s, E::motion_done));  // the arm cannot move from mobile
  EXPECT_FALSE(seq.handle(s, E::power_lost));   // nor does the jump answer the world before it starts
  ASSERT_TRUE(seq.handle(s, E::start));
  EXPECT_FALSE(seq.handle(s, E::motion_done));  // nor before the standing foot is confirmed
  EXPECT_FALSE(seq.handle(s, E::landing_confirmed));
  EXPECT_FALSE(seq.handle(s, E::standing_grip_lost));  // no foot at contact yet: no grip to lose
  EXPECT_EQ(s.phase, P::securing_standing);
  JumpState air = after(3);  // planning: the landing foot is in the air
  EXPECT_FALSE(seq.handle(air, E::landing_slip));
  EXPECT_FALSE(seq.handle(air, E::landing_disagree));
  EXPECT_FALSE(seq.handle(air, E::power_restored));  // it never went
  JumpState finished = after(std::size(kNominal));
  EXPECT_FALSE(seq.handle(finished, E::power_lost));  // done: the mobile controller's
}

TEST(JumpSequence, TheInvariantItself) {
  JumpState s;
  s.phase = P::to_target;
  s.same_surface = false;
  s.standing_contact = s.landing_contact = {Reading::far, Reading::far, false};
  EXPECT_FALSE(JumpSequence::safe(s));  // in the air with no magnet touched
  s.landing = Magnet::touching;
  s.landing_contact = {Reading::contact, Reading::contact, false};
  EXPECT_FALSE(JumpSequence::safe(s));  // touching is not yet attached
  s.landing = Magnet::touched;
  EXPECT_TRUE(JumpSequence::safe(s));
  s.landing_contact.sensor_b = Reading::gap;
  EXPECT_FALSE(JumpSequence::safe(s));  // one sensor is not a confirmation
  s.landing_contact.sensor_b = Reading::contact;
  s.powered = false;
  EXPECT_FALSE(JumpSequence::safe(s));  // unpowered sensors confirm nothing
  s.powered = true;
  s.landing_contact.slipped = true;
  EXPECT_FALSE(JumpSequence::safe(s));  // a foot that slid is not held
  // Mobile: both feet on one surface, each array's sensors agreeing on the gap.
  JumpState m;
  EXPECT_TRUE(JumpSequence::safe(m));
  m.same_surface = false;
  EXPECT_FALSE(JumpSequence::safe(m));
  m.same_surface = true;
  m.landing_contact.sensor_b = Reading::contact;
  EXPECT_FALSE(JumpSequence::safe(m));  // disagreeing
  m.landing_contact = {Reading::far, Reading::far, false};
  EXPECT_FALSE(JumpSequence::safe(m));  // a foot off the steel
  // fault_hold: safe only with both magnets commanded touched.
  m.phase = P::fault_hold;
  m.landing = Magnet::touching;
  EXPECT_FALSE(JumpSequence::safe(m));  // the standing magnet is untouched
  m.standing = Magnet::touched;
  EXPECT_TRUE(JumpSequence::safe(m));
}

TEST(JumpSequence, TheWorldsFailuresEndInFaultHoldWithBothMagnetsCommandedTouched) {
  const JumpSequence seq;
  // The standing foot tears off while the landing foot is in the air.
  JumpState torn = after(4, {E::standing_grip_lost});
  EXPECT_EQ(torn.phase, P::fault_hold);
  EXPECT_EQ(torn.report, "the standing foot lost its grip");
  EXPECT_EQ(torn.standing, Magnet::touching);
  EXPECT_EQ(torn.landing, Magnet::touching);
  EXPECT_EQ(torn.standing_contact.sensor_a, Reading::far);
  EXPECT_FALSE(seq.handle(torn, E::standing_confirmed));  // off the steel: it cannot confirm again
  // The landing foot's sensors disagree while the standing foot is released: the release is
  // reversed (commanded touched again), the landing foot is no longer counted as held.
  const JumpState split = after(8, {E::landing_disagree});
  EXPECT_EQ(split.phase, P::fault_hold);
  EXPECT_EQ(split.standing, Magnet::touching);
  EXPECT_EQ(split.landing, Magnet::touching);
  EXPECT_EQ(split.landing_contact.sensor_b, Reading::gap);
  EXPECT_TRUE(JumpSequence::safe(split));
  // Power lost mid-flight: both commanded touched, nothing confirmed until it returns.
  JumpState dark = after(4, {E::power_lost});
  EXPECT_EQ(dark.phase, P::fault_hold);
  EXPECT_FALSE(dark.powered);
  EXPECT_EQ(dark.standing, Magnet::touching);
  EXPECT_FALSE(seq.handle(dark, E::standing_confirmed));
  ASSERT_TRUE(seq.handle(dark, E::power_restored));
  EXPECT_EQ(dark.phase, P::fault_hold);  // a person decides
  ASSERT_TRUE(seq.handle(dark, E::standing_confirmed));
  EXPECT_TRUE(JumpSequence::held(dark.standing_contact, dark.standing, dark.powered));
  EXPECT_EQ(dark.report, "power lost");
  // A slip while securing the standing foot in the mobile configuration: both clamped.
  const JumpState slid = after(1, {E::standing_slip, E::standing_confirmed});
  EXPECT_EQ(slid.phase, P::fault_hold);
  EXPECT_EQ(slid.standing, Magnet::touched);
  EXPECT_FALSE(slid.standing_contact.slipped);
  EXPECT_EQ(slid.landing, Magnet::touching);
  // A failure after giving up: the report keeps both.
  const JumpState late = after(3, {E::plan_failed, E::plan_failed, E::plan_failed, E::power_lost});
  EXPECT_EQ(late.report, "no plan to the landing pose; then power lost");
}

TEST(JumpSequence, ExhaustiveExplorationProvesTheInvariant) {
  // Every event in every order over the whole reachable graph (finite: it covers orders of any
  // length); the counts are this model's and change only with it (docs/jump_sequence.md).
  struct Expected {
    int retries;
    std::size_t states, transitions, depth;
  };
  for (const Expected x : {Expected{0, 347, 1414, 15}, Expected{1, 660, 2708, 18}, Expected{2, 973, 4002, 19}, Expected{3, 1286, 5296, 20}}) {
    const ExplorationResult r = explore(JumpSequence(x.retries));
    SCOPED_TRACE(testing::Message() << "max retries " << x.retries);
    for (const auto& v : r.violations) ADD_FAILURE() << v;
    EXPECT_TRUE(r.reaches_done);
    EXPECT_TRUE(r.always_reaches_hold);
    EXPECT_EQ(r.states, x.states);
    EXPECT_EQ(r.transitions, x.transitions);
    EXPECT_EQ(r.depth, x.depth);
  }
}

TEST(JumpSequence, TheCheckRejectsBrokenTransitionTables) {
  const JumpSequence real;
  auto check = [&](auto&& mutate) {
    return explore([&](JumpState& s, JumpEvent e) { return mutate(s, e); });
  };
  // A grip loss on the standing foot that releases the landing foot's magnet.
  const ExplorationResult releases_other = check([&](JumpState& s, JumpEvent e) {
    if (!real.handle(s, e)) return false;
    if (e == E::standing_grip_lost) s.landing = Magnet::releasing;
    return true;
  });
  EXPECT_TRUE(has(releases_other, "a failure commanded the landing magnet releasing: " + to_string(after(2)) + " --standing_grip_lost--> "));
  // A landing confirmed by one sensor: the other disagrees, and the standing foot is released anyway.
  const ExplorationResult one_sensor = check([&](JumpState& s, JumpEvent e) {
    if (s.phase == P::securing_landing && e == E::landing_disagree) {
      s.landing_contact.sensor_a = Reading::contact;
      s.landing = Magnet::touched;
      s.standing = Magnet::releasing;
      s.phase = P::releasing_standing;
      return true;
    }
    return real.handle(s, e);
  });
  EXPECT_TRUE(has(one_sensor, kUnsafe + to_string(after(7)) + " --landing_disagree--> releasing_standing{"));
  // A failure that commands untouched: the landing magnet that times out is taken off and the
  // foot retreats (this sequence's table before the world's failures were modelled).
  const ExplorationResult pulls_off = check([&](JumpState& s, JumpEvent e) {
    if (s.phase == P::securing_landing && e == E::timeout && s.retries < 2) {
      s.landing = Magnet::untouched;
      s.landing_contact = {Reading::far, Reading::far, false};
      s.phase = P::retreating;
      ++s.retries;
      return true;
    }
    return real.handle(s, e);
  });
  EXPECT_TRUE(has(pulls_off, "a failure commanded the landing magnet untouched: " + to_string(after(7)) + " --timeout--> retreating{"));
  // A fault_hold that leaves the landing foot's magnet as it was (untouched, in the air).
  const ExplorationResult half_clamp = check([&](JumpState& s, JumpEvent e) {
    const Magnet landing = s.landing;
    if (!real.handle(s, e)) return false;
    if (e == E::power_lost) s.landing = landing;
    return true;
  });
  EXPECT_TRUE(has(half_clamp, "fault_hold without both magnets commanded touched: " + to_string(after(4)) + " --power_lost--> "));
  // A slip the executive does not answer: the arm goes on moving.
  const ExplorationResult ignores_slip = check([&](JumpState& s, JumpEvent e) {
    if (e == E::standing_slip && s.phase == P::to_target) {
      s.standing_contact.slipped = true;
      return true;
    }
    return real.handle(s, e);
  });
  EXPECT_TRUE(has(ignores_slip, kUnsafe + to_string(after(4)) + " --standing_slip--> to_target{"));
  // A wait without a way out: the retreat answers nothing, not even the world.
  const ExplorationResult stuck = check([&](JumpState& s, JumpEvent e) { return s.phase != P::retreating && real.handle(s, e); });
  EXPECT_TRUE(has(stuck, "no hold (done, holding, fault_hold) reachable from " + to_string(after(4, {E::timeout}))));
  EXPECT_FALSE(stuck.always_reaches_hold);
}

TEST(JumpSequence, EveryFailureEndsHeldOrRetreats) {
  // From each state on the nominal path, inject each failure: the result is a retreat or a re-plan
  // (standing foot held), a hold, or fault_hold with both magnets commanded touched; no magnet is
  // ever commanded towards untouched.
  const JumpSequence seq(1);
  for (std::size_t k = 0; k < std::size(kNominal); ++k) {
    const JumpState s = after(k, {}, 1);
    for (int ev = 0; ev < kJumpEvents; ++ev) {
      const JumpEvent f = static_cast<JumpEvent>(ev);
      JumpState t = s;
      if (!failure(f) || !seq.handle(t, f)) continue;
      SCOPED_TRACE(to_string(s) + " + " + to_string(f) + " -> " + to_string(t));
      EXPECT_TRUE(JumpSequence::safe(t));
      EXPECT_TRUE(t.phase == P::retreating || t.phase == P::planning || t.phase == P::holding || t.phase == P::fault_hold);
      if (t.phase == P::holding || t.phase == P::fault_hold) {
        EXPECT_FALSE(t.report.empty());
      }
      if (t.phase == P::fault_hold) {
        EXPECT_TRUE(t.standing == Magnet::touching || t.standing == Magnet::touched);
        EXPECT_TRUE(t.landing == Magnet::touching || t.landing == Magnet::touched);
      } else {
        EXPECT_EQ(t.standing, s.standing);
        EXPECT_EQ(t.landing, s.landing);
      }
    }
  }
}
