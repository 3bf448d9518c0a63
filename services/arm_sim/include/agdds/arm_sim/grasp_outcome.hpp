#pragma once
// The grasp outcome rule (method.md section 6), apart from the simulation that gathers its facts:
// a pure function, tested by a table (tests/unit/arm_sim/test_grasp_outcome.cpp).

#include <string>

namespace agdds::arm_sim {

enum class GraspOutcome { kSuccess, kDrop, kFail };
const char* outcome_name(GraspOutcome outcome);

/// Fail allows the target to move by less than this: a freed target in a pile settles a
/// millimetre on its own, a grasp that pushed it 1 cm or more reached it (Drop).
inline constexpr double kFailMaxTargetDisplacementM = 0.01;
/// Fingers whose opening is below this after closing hold nothing between them (a thin wall
/// squeezed below it, e.g. a bowl's 4 mm rim ending at 2.9-3.5 mm, still touches the target).
inline constexpr double kClosedOnNothingM = 0.003;

/// What the trial observed, all the outcome depends on.
struct TrialFacts {
  enum class Stop {
    kRanToEnd,          ///< the whole schedule ran
    kEmptyAfterClosing, ///< stopped after closing: the fingers closed on nothing, not touching the target
    kLostDuringLift,    ///< stopped during the lift: fingers that held something closed on nothing
    kStepBudget,        ///< stopped at the integrator step budget: judged on the state reached
  };
  Stop stop = Stop::kRanToEnd;
  bool held_after_closing = false;   ///< opening >= kClosedOnNothingM or a finger on the target after closing
  double target_max_displacement_m = 0.0;
  double target_lift_m = 0.0;        ///< target centre height gain at the end
  double commanded_lift_m = 0.1;     ///< > 0
  double final_width_m = 0.0;        ///< finger opening at the end
  int fingers_on_target_at_end = 0;  ///< 0-2
  int lifted_other_id = -1;          ///< a non-target object that ended lifted, or -1
  double simulated_s = 0.0;          ///< when the trial stopped (for the detail text)
};

struct ClassifiedOutcome {
  GraspOutcome outcome = GraspOutcome::kFail;
  std::string detail;  ///< why, for logs and replies
};

/// Success: the target ended above half the commanded lift with the fingers still on it (open
/// >= kClosedOnNothingM, or a finger touching it). Fail: the fingers closed on nothing and the
/// target moved less than kFailMaxTargetDisplacementM, nothing else lifted. Drop: everything else
/// (reached the target but did not lift it, lost it, lifted another object).
ClassifiedOutcome classify_outcome(const TrialFacts& facts);

/// The target was contacted: a finger touched it after closing, or it moved by more than Fail allows.
inline bool target_contacted(int fingers_on_target_after_closing, double target_max_displacement_m) {
  return fingers_on_target_after_closing > 0 || target_max_displacement_m > kFailMaxTargetDisplacementM;
}

}  // namespace agdds::arm_sim
