#include "agdds/arm_sim/grasp_trial.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "agdds/arm_sim/grasp_precheck.hpp"
#include "agdds/robot/inverse_kinematics.hpp"
#include "cpu_time.hpp"
#include "trial_system.hpp"

namespace agdds::arm_sim {

double preshape_opening(double width_m, double margin_m) {
  const double full = 2 * kFingerStrokeM;
  return width_m > 0 && std::isfinite(width_m) ? std::min(full, width_m + margin_m) : full;
}

namespace {

// Advances the trial to time t. False once the integrator has taken more than max_steps steps in
// all (0: no limit). CPodes hands control back every 500 internal steps (its default step limit,
// which the TimeStepper otherwise swallows), so the budget is checked that often; the integration
// itself is the same as one plain stepTo(t).
bool advance_to(SimTK::TimeStepper& ts, const SimTK::Integrator& integ, double t, int max_steps) {
  while (true) {
    const SimTK::Integrator::SuccessfulStepStatus status = ts.stepTo(t);
    if (max_steps > 0 && integ.getNumStepsTaken() > max_steps) return false;
    if (integ.getTime() >= t || status == SimTK::Integrator::EndOfSimulation) return true;
  }
}

// One trial: the system built once (TrialSystem), then the schedule's 10 ms ticks; the hand is
// floating (arm == nullptr) or moved by the whole arm along `plan`.
GraspTrialResult run_trial(const Scene& scene, const robot::RobotDescription& robot, const GraspCandidate& grasp,
                           const GraspTrialOptions& o, const robot::RobotModel* arm, const ArmGraspPlan* plan) {
  using S = GraspSchedule;
  const double cpu0 = cpu_seconds();
  TrialSystem sys(scene, robot, grasp, o, arm, plan);
  GraspTrialResult r;
  r.free_objects = sys.free_objects();
  r.support_objects = sys.support_objects();

  SimTK::CPodesIntegrator integ(sys.system(), SimTK::CPodes::BDF, SimTK::CPodes::Newton);
  integ.setAccuracy(o.accuracy);
  integ.setAllowInterpolation(false);
  integ.setMaximumStepSize(S::tick_s);
  SimTK::TimeStepper ts(sys.system(), integ);
  ts.setReportAllSignificantStates(true);  // so advance_to sees each step-limit return
  ts.initialize(sys.initial_state());

  const size_t target = sys.target_index();
  std::vector<Eigen::Vector3d> start(scene.objects.size());
  for (size_t i = 0; i < start.size(); ++i) start[i] = scene.objects[i].world_T_object * scene.objects[i].model.bounds_centre_m;
  auto to_eigen = [](const SimTK::Vec3& v) { return Eigen::Vector3d(v[0], v[1], v[2]); };
  auto to_vec3 = [](const Eigen::Vector3d& v) { return SimTK::Vec3(v.x(), v.y(), v.z()); };
  const Eigen::Vector3d pregrasp_F = to_eigen(sys.pregrasp_F()), lift_F = to_eigen(sys.lift_F());
  TrialFacts facts;
  facts.commanded_lift_m = o.lift_m;
  // After closing: the fingers hold something, by their opening or by touching the target (a thin
  // wall squeezed below 3 mm: a bowl's 4 mm rim ended at 2.9-3.5 mm).
  bool held = false;
  for (double t = S::tick_s; t <= S::t_end + 1e-9; t += S::tick_s) {
    sys.set_finger_goal(S::finger_goal(t, sys.finger_open_m()));
    if (arm) {
      if (S::arm_lift_starts(t)) sys.follow_lift(S::t_close);
    } else {
      const S::HandSetPoint sp = S::floating_hand(t, pregrasp_F, lift_F);
      sys.set_hand_goal(to_vec3(sp.position_F), to_vec3(sp.velocity_F));
    }
    if (!advance_to(ts, integ, t, o.max_integrator_steps)) {
      facts.stop = TrialFacts::Stop::kStepBudget;
      r.step_budget_hit = true;
      break;
    }
    const SimTK::State& s = integ.getState();
    r.max_tracking_error_rad = std::max(r.max_tracking_error_rad, sys.tracking_error_rad(s));
    r.target_max_displacement_m = std::max(r.target_max_displacement_m, (sys.object_centre(s, target) - start[target]).norm());
    if (o.stop_when_decided && t > S::t_close + 5e-3 && held && sys.finger_opening_m(s) < kClosedOnNothingM &&
        sys.fingers_on_target(s, nullptr) == 0) {
      // The fingers held something after closing and have now closed on nothing: whatever the
      // rest of the lift does, the outcome is Drop.
      facts.stop = TrialFacts::Stop::kLostDuringLift;
      break;
    }
    if (S::closing_tick(t)) {
      r.closed_width_m = sys.finger_opening_m(s);
      r.fingers_on_target = sys.fingers_on_target(s, &r.touched_other_ids);
      held = r.closed_width_m >= kClosedOnNothingM || r.fingers_on_target > 0;
      // Closed on nothing (and not touching the target): nothing the rest of the trial does
      // changes the outcome (classify_outcome). Pile grasps often end so.
      if (o.stop_when_decided && !held) {
        facts.stop = TrialFacts::Stop::kEmptyAfterClosing;
        break;
      }
    }
  }
  const SimTK::State& s = integ.getState();
  r.final_width_m = sys.finger_opening_m(s);
  r.target_lift_m = sys.object_centre(s, target).z() - start[target].z();
  for (size_t i = 0; i < scene.objects.size(); ++i)
    if (i != target && sys.object_centre(s, i).z() - start[i].z() > 0.5 * o.lift_m) r.lifted_other_id = scene.objects[i].id;
  r.simulated_s = s.getTime();
  r.integrator_steps = integ.getNumStepsTaken();
  for (size_t i = 0; i < scene.objects.size(); ++i) r.final_world_T_object.push_back(sys.object_pose(s, i));
  r.final_world_T_hand = sys.hand_pose(s);
  r.final_finger_q_m[0] = sys.finger_q_m(s, 0);
  r.final_finger_q_m[1] = sys.finger_q_m(s, 1);
  r.final_q = sys.arm_q(s);
  r.cpu_s = cpu_seconds() - cpu0;

  facts.held_after_closing = held;
  facts.target_max_displacement_m = r.target_max_displacement_m;
  facts.target_lift_m = r.target_lift_m;
  facts.final_width_m = r.final_width_m;
  facts.fingers_on_target_at_end = sys.fingers_on_target(s, nullptr);
  facts.lifted_other_id = r.lifted_other_id;
  facts.simulated_s = r.simulated_s;
  ClassifiedOutcome c = classify_outcome(facts);
  r.outcome = c.outcome;
  r.detail = std::move(c.detail);
  return r;
}

}  // namespace

Scene scene_after_trial(const Scene& scene, const GraspTrialResult& result) {
  Scene after = scene;
  for (size_t i = 0; i < after.objects.size() && i < result.final_world_T_object.size(); ++i)
    after.objects[i].world_T_object = result.final_world_T_object[i];
  return after;
}

GraspTrialResult run_floating_grasp_trial(const Scene& scene, const robot::RobotDescription& robot,
                                          const GraspCandidate& grasp, const GraspTrialOptions& o) {
  return run_trial(scene, robot, grasp, o, nullptr, nullptr);
}

GraspTrialResult run_arm_grasp_trial(const Scene& scene, const robot::RobotModel& model, const ArmGraspPlan& plan,
                                     const GraspCandidate& grasp, const GraspTrialOptions& o) {
  if (!plan.ok()) throw std::invalid_argument("run_arm_grasp_trial: no plan (" + plan.reason + ")");
  if (plan.q_pregrasp.size() != model.dof())
    throw std::invalid_argument("run_arm_grasp_trial: plan size differs from the robot's dof");
  return run_trial(scene, model.description(), grasp, o, &model, &plan);
}

ArmGraspPlan plan_arm_grasp(const robot::RobotModel& model, const Eigen::VectorXd& q_seed, const GraspCandidate& grasp,
                            const GraspTrialOptions& o, double descent_m) {
  ArmGraspPlan plan;
  const int tcp = model.description().link_index(o.tcp_link);
  const Pose& g = grasp.world_T_tcp;
  const Eigen::Vector3d approach = g.linear().col(2);
  // Fingers open in every waypoint (the tracker drives the fingers separately anyway).
  auto open = [&](Eigen::VectorXd q) {
    for (const auto& f : o.finger_joints) q[model.q_index(f)] = grasp.finger_q_m();
    return q;
  };
  const Eigen::Vector3d start = g.translation() - o.pregrasp_m * approach;  // the pregrasp
  robot::IkOptions ik;
  ik.initial_q = q_seed;
  ik.random_seeds = 6;
  Pose pose = g;
  pose.translation() = start;
  robot::IkResult r = robot::solve_ik(model, tcp, pose, ik);
  if (!r.reachable) {
    plan.reason = "pregrasp unreachable: " + r.reason;
    return plan;
  }
  plan.q_pregrasp = open(r.q);
  // Each further pose from the previous solution only: a continuous path or none.
  ik.random_seeds = 0;
  constexpr double kMaxJumpRad = 0.2;
  auto line = [&](const Eigen::Vector3d& from, const Eigen::Vector3d& to, int steps, const Eigen::VectorXd& q_from,
                  const char* what, std::vector<Eigen::VectorXd>* out) {
    out->assign(1, q_from);
    for (int k = 1; k <= steps; ++k) {
      pose.translation() = from + (to - from) * (static_cast<double>(k) / steps);
      ik.initial_q = out->back();
      r = robot::solve_ik(model, tcp, pose, ik);
      if (!r.reachable) {
        plan.reason = std::string(what) + " unreachable at step " + std::to_string(k) + ": " + r.reason;
        return false;
      }
      if ((r.q - out->back()).cwiseAbs().maxCoeff() > kMaxJumpRad) {
        plan.reason = std::string(what) + ": the IK solution jumps between branches at step " + std::to_string(k);
        return false;
      }
      out->push_back(open(r.q));
    }
    return true;
  };
  auto cm_steps = [](double length_m) { return std::max(1, static_cast<int>(std::ceil(length_m / 0.01))); };
  std::vector<Eigen::VectorXd> approach_q, lift_q;
  const Eigen::Vector3d lifted = g.translation() + Eigen::Vector3d(0, 0, o.lift_m);
  if (!line(start, g.translation(), cm_steps(o.pregrasp_m), plan.q_pregrasp, "approach", &approach_q)) return plan;
  if (!line(g.translation(), lifted, cm_steps(o.lift_m), approach_q.back(), "lift", &lift_q)) return plan;
  // The descent, computed outward from the pregrasp (continuous with it), then reversed.
  if (descent_m > 0) {
    if (line(start, start - descent_m * approach, cm_steps(descent_m), plan.q_pregrasp, "descent", &plan.descent))
      std::reverse(plan.descent.begin(), plan.descent.end());
    else
      plan.descent.clear();
    plan.reason.clear();
  }
  using Timing = robot::JointTrajectory::Timing;
  plan.approach = robot::JointTrajectory(approach_q, GraspSchedule::t_approach, Timing::kLinear);
  plan.lift = robot::JointTrajectory(lift_q, GraspSchedule::t_lift - GraspSchedule::t_close, Timing::kLinear);
  return plan;
}

}  // namespace agdds::arm_sim
