// The trial's schedule as a table: at time t, these set points (apart from the Simbody system
// that follows them, services/arm_sim/src/trial_system.cpp).
#include <gtest/gtest.h>

#include "agdds/arm_sim/grasp_trial.hpp"

namespace agdds::arm_sim {
namespace {

using S = GraspSchedule;

TEST(GraspSchedule, FloatingHandFollowsTheTable) {
  const Eigen::Vector3d pre(0, 0, -0.05), lift(0, 0.06, 0.08);
  struct Row {
    double t;
    Eigen::Vector3d position, velocity;
    double finger;  // goal with the fingers open at 0.03 m
  };
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  const Row rows[] = {
      {0.0, pre, -pre / 0.3, 0.03},                       // at the pregrasp, moving in
      {0.15, 0.5 * pre, -pre / 0.3, 0.03},                // half way along the approach
      {0.3, zero, -pre / 0.3, 0.03},                      // at the grasp as the approach ends
      {0.31, zero, zero, 0.0},                            // closing: still, fingers closing
      {0.6, zero, zero, 0.0},                             // closed
      {0.8, 0.5 * lift, lift / 0.4, 0.0},                 // half way up
      {1.0, lift, lift / 0.4, 0.0},                       // lifted
      {1.2, lift, zero, 0.0},                             // held
      {1.3, lift, zero, 0.0},
  };
  for (const Row& r : rows) {
    const S::HandSetPoint sp = S::floating_hand(r.t, pre, lift);
    EXPECT_LT((sp.position_F - r.position).norm(), 1e-12) << "t = " << r.t;
    EXPECT_LT((sp.velocity_F - r.velocity).norm(), 1e-12) << "t = " << r.t;
    EXPECT_EQ(S::finger_goal(r.t, 0.03), r.finger) << "t = " << r.t;
  }
}

TEST(GraspSchedule, SetPointsAreContinuousInPositionOverTheTicks) {
  // The hand's position set point never jumps by more than one tick of its fastest phase.
  const Eigen::Vector3d pre(0, 0, -0.05), lift(0, 0, 0.10);
  Eigen::Vector3d last = S::floating_hand(0.0, pre, lift).position_F;
  const double max_step = S::tick_s * std::max(pre.norm() / S::t_approach, lift.norm() / (S::t_lift - S::t_close));
  for (double t = S::tick_s; t <= S::t_end + 1e-9; t += S::tick_s) {
    const Eigen::Vector3d p = S::floating_hand(t, pre, lift).position_F;
    EXPECT_LE((p - last).norm(), max_step + 1e-12) << "t = " << t;
    last = p;
  }
  EXPECT_LT((last - lift).norm(), 1e-12);
}

TEST(GraspSchedule, ArmLiftStartsInOneTickAndFactsAreReadAtClosing) {
  // Over the ticks the trial runs (accumulated like the trial's loop), exactly one starts the
  // arm's lift, the one after closing, and exactly one is the closing tick.
  int lift_starts = 0, closing = 0;
  double lift_t = 0, closing_t = 0;
  for (double t = S::tick_s; t <= S::t_end + 1e-9; t += S::tick_s) {
    if (S::arm_lift_starts(t)) ++lift_starts, lift_t = t;
    if (S::closing_tick(t)) ++closing, closing_t = t;
  }
  EXPECT_EQ(lift_starts, 1);
  EXPECT_EQ(closing, 1);
  EXPECT_NEAR(closing_t, S::t_close, 1e-9);
  EXPECT_NEAR(lift_t, S::t_close + S::tick_s, 1e-9);
}

}  // namespace
}  // namespace agdds::arm_sim
