// The grasp outcome rule as a table: given the trial's facts, then this outcome.
#include <gtest/gtest.h>

#include "agdds/arm_sim/grasp_outcome.hpp"

namespace agdds::arm_sim {
namespace {

using Stop = TrialFacts::Stop;

struct Row {
  const char* name;
  TrialFacts facts;
  GraspOutcome expected;
  const char* detail_starts;
};

TrialFacts facts(Stop stop, bool held, double moved_m, double lift_m, double width_m, int fingers_at_end,
                 int lifted_other = -1) {
  TrialFacts f;
  f.stop = stop;
  f.held_after_closing = held;
  f.target_max_displacement_m = moved_m;
  f.target_lift_m = lift_m;
  f.commanded_lift_m = 0.10;
  f.final_width_m = width_m;
  f.fingers_on_target_at_end = fingers_at_end;
  f.lifted_other_id = lifted_other;
  f.simulated_s = 0.8;
  return f;
}

TEST(ClassifyOutcome, FollowsTheTable) {
  const Row rows[] = {
      {"lifted and held between the fingers", facts(Stop::kRanToEnd, true, 0.10, 0.09, 0.04, 2), GraspOutcome::kSuccess, "target held"},
      {"lifted, a thin wall squeezed below 3 mm but touched", facts(Stop::kRanToEnd, true, 0.10, 0.09, 0.002, 1), GraspOutcome::kSuccess, "target held"},
      {"lifted just over half the lift", facts(Stop::kRanToEnd, true, 0.06, 0.051, 0.03, 2), GraspOutcome::kSuccess, "target held"},
      {"lifted less than half the lift", facts(Stop::kRanToEnd, true, 0.05, 0.049, 0.03, 2), GraspOutcome::kDrop, "target touched"},
      {"lifted but no longer held at the end", facts(Stop::kRanToEnd, true, 0.10, 0.09, 0.002, 0), GraspOutcome::kDrop, "target touched"},
      {"closed on nothing, target still", facts(Stop::kRanToEnd, false, 0.002, 0.0, 0.0, 0), GraspOutcome::kFail, "fingers closed on nothing"},
      {"closed on nothing, target settled 9 mm", facts(Stop::kRanToEnd, false, 0.009, 0.0, 0.0, 0), GraspOutcome::kFail, "fingers closed on nothing"},
      {"closed on nothing, target pushed 1 cm", facts(Stop::kRanToEnd, false, 0.010, 0.0, 0.0, 0), GraspOutcome::kDrop, "target touched"},
      {"closed on nothing, another object lifted", facts(Stop::kRanToEnd, false, 0.0, 0.0, 0.0, 0, 4), GraspOutcome::kDrop, "lifted another object (id 4)"},
      {"stopped empty after closing, target still", facts(Stop::kEmptyAfterClosing, false, 0.003, 0.0, 0.0, 0), GraspOutcome::kFail, "fingers closed on nothing (stopped"},
      {"stopped empty after closing, target pushed", facts(Stop::kEmptyAfterClosing, false, 0.02, 0.0, 0.0, 0), GraspOutcome::kDrop, "target pushed"},
      {"stopped: lost during the lift", facts(Stop::kLostDuringLift, true, 0.05, 0.04, 0.0, 0), GraspOutcome::kDrop, "target lost"},
      {"stopped: lost during the lift, even if high", facts(Stop::kLostDuringLift, true, 0.10, 0.09, 0.0, 0), GraspOutcome::kDrop, "target lost"},
  };
  for (const Row& r : rows) {
    const ClassifiedOutcome c = classify_outcome(r.facts);
    EXPECT_EQ(c.outcome, r.expected) << r.name << ": got " << outcome_name(c.outcome) << " (" << c.detail << ")";
    EXPECT_EQ(c.detail.rfind(r.detail_starts, 0), 0u) << r.name << ": detail '" << c.detail << "'";
  }
}

TEST(ClassifyOutcome, TargetContactMeansAFingerOnItOrMovedMoreThanFailAllows) {
  EXPECT_TRUE(target_contacted(1, 0.0));
  EXPECT_TRUE(target_contacted(0, 0.011));
  EXPECT_FALSE(target_contacted(0, 0.01));
  EXPECT_FALSE(target_contacted(0, 0.0));
}

}  // namespace
}  // namespace agdds::arm_sim
