#include <gtest/gtest.h>

#include "ara/planning/jump_sequence.hpp"

using namespace ara::planning;

TEST(JumpSequence, NominalJumpFollowsThePapersOrder) {
  const JumpSequence seq;
  JumpState s;
  const JumpEvent order[] = {JumpEvent::start,        JumpEvent::standing_confirmed, JumpEvent::motion_done,
                             JumpEvent::plan_ok,      JumpEvent::motion_done,        JumpEvent::motion_done,
                             JumpEvent::contact_confirmed, JumpEvent::landing_confirmed, JumpEvent::standing_confirmed,
                             JumpEvent::motion_done,  JumpEvent::standing_confirmed, JumpEvent::standing_confirmed,
                             JumpEvent::landing_confirmed};
  const JumpPhase expected[] = {JumpPhase::securing_standing, JumpPhase::to_convenient, JumpPhase::planning,
                                JumpPhase::to_target, JumpPhase::approaching, JumpPhase::confirming_contact,
                                JumpPhase::securing_landing, JumpPhase::releasing_standing, JumpPhase::following,
                                JumpPhase::securing_follower, JumpPhase::to_mobile, JumpPhase::to_mobile, JumpPhase::done};
  for (std::size_t k = 0; k < std::size(order); ++k) {
    ASSERT_TRUE(seq.handle(s, order[k])) << "step " << k << " " << to_string(order[k]) << " in " << to_string(s.phase);
    EXPECT_EQ(s.phase, expected[k]) << "step " << k;
    EXPECT_TRUE(JumpSequence::safe(s)) << "step " << k;
  }
  EXPECT_EQ(s.standing, Magnet::untouched);
  EXPECT_EQ(s.landing, Magnet::untouched);
  EXPECT_TRUE(s.same_surface);
}

TEST(JumpSequence, GuardsRefuseOutOfOrderEvents) {
  const JumpSequence seq;
  JumpState s;
  EXPECT_FALSE(seq.handle(s, JumpEvent::motion_done));  // the arm cannot move from mobile
  ASSERT_TRUE(seq.handle(s, JumpEvent::start));
  EXPECT_FALSE(seq.handle(s, JumpEvent::motion_done));  // nor before the standing foot is confirmed
  EXPECT_FALSE(seq.handle(s, JumpEvent::landing_confirmed));
  EXPECT_EQ(s.phase, JumpPhase::securing_standing);
}

TEST(JumpSequence, TheInvariantItself) {
  JumpState s;
  s.same_surface = false;
  EXPECT_FALSE(JumpSequence::safe(s));  // in the air with no magnet touched
  s.landing = Magnet::touching;
  EXPECT_FALSE(JumpSequence::safe(s));  // touching is not yet attached
  s.landing = Magnet::touched;
  EXPECT_TRUE(JumpSequence::safe(s));
  s.landing = Magnet::releasing;
  s.standing = Magnet::touched;
  EXPECT_TRUE(JumpSequence::safe(s));
}

TEST(JumpSequence, ExhaustiveExplorationProvesTheInvariant) {
  for (int retries : {0, 1, 2, 3}) {
    const ExplorationResult r = explore(JumpSequence(retries));
    SCOPED_TRACE(testing::Message() << "max retries " << retries);
    for (const auto& v : r.violations) ADD_FAILURE() << v;
    EXPECT_TRUE(r.reaches_done);
    EXPECT_TRUE(r.always_terminates);
    EXPECT_GT(r.states, 20u);
    EXPECT_GT(r.transitions, r.states);
    std::cout << "retries " << retries << ": " << r.states << " states, " << r.transitions << " transitions" << std::endl;
  }
}

TEST(JumpSequence, EveryFailureEndsHeldOrRetreats) {
  // From each phase on the nominal path, inject each failure: the result is a retreat (standing
  // foot held), a hold, or an abort on the start surface — never a released foot in the air.
  const JumpSequence seq(1);
  const JumpEvent nominal[] = {JumpEvent::start, JumpEvent::standing_confirmed, JumpEvent::motion_done, JumpEvent::plan_ok,
                               JumpEvent::motion_done, JumpEvent::motion_done, JumpEvent::contact_confirmed,
                               JumpEvent::landing_confirmed, JumpEvent::standing_confirmed, JumpEvent::motion_done,
                               JumpEvent::standing_confirmed};
  const JumpEvent failures[] = {JumpEvent::plan_failed, JumpEvent::ik_failed, JumpEvent::contact_not_confirmed,
                                JumpEvent::standing_disagree, JumpEvent::landing_disagree, JumpEvent::timeout};
  for (std::size_t k = 0; k <= std::size(nominal); ++k) {
    JumpState s;
    for (std::size_t i = 0; i < k; ++i) ASSERT_TRUE(seq.handle(s, nominal[i]));
    for (const JumpEvent f : failures) {
      JumpState t = s;
      if (!seq.handle(t, f)) continue;
      EXPECT_TRUE(JumpSequence::safe(t)) << to_string(s.phase) << " + " << to_string(f);
      const bool ok = t.phase == JumpPhase::retreating || t.phase == JumpPhase::holding || t.phase == JumpPhase::aborted ||
                      t.phase == JumpPhase::planning;
      EXPECT_TRUE(ok) << to_string(s.phase) << " + " << to_string(f) << " -> " << to_string(t.phase);
      if (t.phase == JumpPhase::holding || t.phase == JumpPhase::aborted) {
        EXPECT_FALSE(t.report.empty());
      }
    }
  }
}
