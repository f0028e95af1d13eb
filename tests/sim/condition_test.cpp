// The condition language's logic on synthetic inputs (no simulation): combinators, latches, hold
// timers, start times and order; the physical kinds are covered by outcome_test and teacher_test.
#include "seqsync/sim/condition.hpp"

#include <gtest/gtest.h>

namespace seqsync::sim {
namespace {

// Two flows, two MPs each.
struct Inputs {
  int active[2] = {-1, -1};
  double started[4] = {-1, -1, -1, -1};
  char broken[2] = {0, 0};
  ConditionInputs at(double t) {
    ConditionInputs in;
    in.flows = 2;
    in.active = active;
    in.started = started;
    in.max_mps = 2;
    in.order_broken = broken;
    in.t = t;
    return in;
  }
};

Condition leaf(ConditionKind kind, int flow = -1, int mp = -1) {
  Condition c;
  c.kind = kind;
  c.flow = flow;
  c.mp = mp;
  return c;
}

Condition parent(ConditionKind kind, std::vector<int> children, double hold = 0.0) {
  Condition c;
  c.kind = kind;
  c.children = std::move(children);
  c.hold = hold;
  return c;
}

TEST(Condition, LogicOverStartsAndActiveMps) {
  // 0: started(0, 1); 1: active(1, 0); 2: all(0, 1); 3: any(0, 1); 4: not(0)
  std::vector<Condition> t = {leaf(ConditionKind::started, 0, 1), leaf(ConditionKind::active, 1, 0),
                              parent(ConditionKind::all, {0, 1}), parent(ConditionKind::any, {0, 1}),
                              parent(ConditionKind::negation, {0})};
  ConditionState s(t);
  Inputs in;
  EXPECT_FALSE(s.evaluate(t, 2, in.at(0.0)));
  EXPECT_FALSE(s.evaluate(t, 3, in.at(0.0)));
  EXPECT_TRUE(s.evaluate(t, 4, in.at(0.0)));
  EXPECT_TRUE(s.evaluate(t, -1, in.at(0.0)));  // no condition: always
  in.active[1] = 0;
  EXPECT_FALSE(s.evaluate(t, 2, in.at(0.1)));
  EXPECT_TRUE(s.evaluate(t, 3, in.at(0.1)));
  in.started[0 * 2 + 1] = 0.2;
  EXPECT_TRUE(s.evaluate(t, 2, in.at(0.2)));
  EXPECT_FALSE(s.evaluate(t, 4, in.at(0.2)));
}

TEST(Condition, HoldNeedsAnUnbrokenStretchAndEverLatches) {
  // 0: active(0, 1); 1: active(0, 1) held 0.5 s; 2: ever(0)
  std::vector<Condition> t = {leaf(ConditionKind::active, 0, 1), parent(ConditionKind::all, {0}, 0.5),
                              parent(ConditionKind::ever, {0})};
  ConditionState s(t);
  Inputs in;
  in.active[0] = 1;
  EXPECT_FALSE(s.evaluate(t, 1, in.at(1.0)));
  EXPECT_FALSE(s.evaluate(t, 1, in.at(1.3)));
  in.active[0] = 0;  // a break restarts the clock
  EXPECT_FALSE(s.evaluate(t, 1, in.at(1.4)));
  // ever latches what it saw: node 2 was not evaluated while its child held, so it has not latched.
  EXPECT_FALSE(s.evaluate(t, 2, in.at(1.4)));
  in.active[0] = 1;
  EXPECT_TRUE(s.evaluate(t, 2, in.at(1.5)));
  EXPECT_FALSE(s.evaluate(t, 1, in.at(1.5)));
  EXPECT_FALSE(s.evaluate(t, 1, in.at(1.9)));
  EXPECT_TRUE(s.evaluate(t, 1, in.at(2.0)));
  in.active[0] = 0;
  EXPECT_TRUE(s.evaluate(t, 2, in.at(2.1)));  // latched
  s.reset(t);
  EXPECT_FALSE(s.evaluate(t, 2, in.at(2.2)));
}

TEST(Condition, StartedApartAndOrder) {
  Condition apart = leaf(ConditionKind::started_apart, 0, 1);
  apart.flow2 = 1;
  apart.mp2 = 1;
  apart.value = 0.3;
  std::vector<Condition> t = {apart, leaf(ConditionKind::order_broken, -1), leaf(ConditionKind::order_broken, 1)};
  ConditionState s(t);
  Inputs in;
  EXPECT_FALSE(s.evaluate(t, 0, in.at(5.0)));  // neither started
  in.started[1] = 5.0;                         // flow 0 starts MP 1 at 5 s
  EXPECT_FALSE(s.evaluate(t, 0, in.at(5.3)));
  EXPECT_TRUE(s.evaluate(t, 0, in.at(5.31)));  // the other is more than 0.3 s late
  in.started[3] = 5.2;                         // ... it started 0.2 s after
  EXPECT_FALSE(s.evaluate(t, 0, in.at(9.0)));
  in.started[3] = 5.5;
  EXPECT_TRUE(s.evaluate(t, 0, in.at(9.0)));
  EXPECT_FALSE(s.evaluate(t, 1, in.at(0.0)));
  in.broken[0] = 1;
  EXPECT_TRUE(s.evaluate(t, 1, in.at(0.0)));   // any flow
  EXPECT_FALSE(s.evaluate(t, 2, in.at(0.0)));  // flow 1 only
}

}  // namespace
}  // namespace seqsync::sim
