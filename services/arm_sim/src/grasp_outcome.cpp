#include "agdds/arm_sim/grasp_outcome.hpp"

namespace agdds::arm_sim {

const char* outcome_name(GraspOutcome o) {
  switch (o) {
    case GraspOutcome::kSuccess: return "success";
    case GraspOutcome::kDrop: return "drop";
    case GraspOutcome::kFail: return "fail";
  }
  return "?";
}

ClassifiedOutcome classify_outcome(const TrialFacts& f) {
  using Stop = TrialFacts::Stop;
  const bool barely_moved = f.target_max_displacement_m < kFailMaxTargetDisplacementM;
  switch (f.stop) {
    case Stop::kEmptyAfterClosing:
      // Closed on nothing: the lift cannot make it a Success, and the displacement only grows.
      if (barely_moved) return {GraspOutcome::kFail, "fingers closed on nothing (stopped after closing)"};
      return {GraspOutcome::kDrop, "target pushed " + std::to_string(f.target_max_displacement_m) +
                                       " m, then the fingers closed on nothing (stopped after closing)"};
    case Stop::kLostDuringLift:
      return {GraspOutcome::kDrop, "target lost: the fingers closed on nothing during the lift (stopped at " +
                                       std::to_string(f.simulated_s) + " s)"};
    case Stop::kStepBudget: {
      // Judged as if the schedule had ended there (a Success still needs the target lifted).
      TrialFacts ended = f;
      ended.stop = Stop::kRanToEnd;
      ClassifiedOutcome c = classify_outcome(ended);
      c.detail = "the physics stopped at its step budget at " + std::to_string(f.simulated_s) + " s simulated; " + c.detail;
      return c;
    }
    case Stop::kRanToEnd:
      break;
  }
  if (f.target_lift_m > 0.5 * f.commanded_lift_m &&
      (f.final_width_m > kClosedOnNothingM || f.fingers_on_target_at_end > 0))
    return {GraspOutcome::kSuccess, "target held " + std::to_string(f.target_lift_m) + " m above its start"};
  if (!f.held_after_closing && barely_moved && f.lifted_other_id < 0)
    return {GraspOutcome::kFail, "fingers closed on nothing"};
  return {GraspOutcome::kDrop, f.lifted_other_id >= 0 ? "lifted another object (id " + std::to_string(f.lifted_other_id) + ")"
                                                      : "target touched or lifted, then lost"};
}

}  // namespace agdds::arm_sim
