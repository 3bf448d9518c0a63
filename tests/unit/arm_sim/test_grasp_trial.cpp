#include <gtest/gtest.h>

#include <cstdio>

#include "agdds/arm_sim/arm_motion.hpp"
#include "agdds/arm_sim/grasp_trial.hpp"
#include "agdds/robot/robot_model.hpp"

namespace agdds::arm_sim {
namespace {

SceneObject box_at(int id, const Eigen::Vector3d& position) {
  SceneObject box;
  box.id = id;
  std::vector<robot::TriangleMesh> parts{robot::make_box_mesh({0.04, 0.04, 0.04}, 3)};
  for (auto& v : parts[0].vertices) v.z() += 0.02;  // origin on the bottom face
  box.model.parts = parts;
  box.model.render_mesh = parts[0];
  box.model.mass_kg = 0.1;
  box.model.friction = 0.9;
  compute_mass_properties(parts, 0.1, &box.model.com_m, &box.model.inertia_com_kgm2);
  box.model.bounds_centre_m = Eigen::Vector3d(0, 0, 0.02);
  box.model.bounding_radius_m = 0.035;
  box.world_T_object.translation() = position;
  return box;
}

// One 4 cm box on the table at the workspace centre, the target.
Scene single_box_scene() {
  Scene s;
  s.kind = "test";
  s.objects.push_back(box_at(0, {0.5, 0.0, 0.0005}));
  s.target_id = 0;
  return s;
}

Pose top_down(const Eigen::Vector3d& tcp) {
  Pose T = Pose::Identity();
  T.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  T.translation() = tcp;
  return T;
}

class FloatingGrasp : public ::testing::Test {
 protected:
  robot::RobotDescription robot = robot::parse_urdf_file(std::string(AGDDS_ARM_SIM_MODELS_DIR) + "/panda_like.urdf");
  Scene scene = single_box_scene();
};

TEST_F(FloatingGrasp, GivenATopDownGraspOfTheBoxThenItIsLiftedAndHeld) {
  const GraspTrialResult r = run_floating_grasp_trial(scene, robot, {top_down({0.5, 0.0, 0.025})});
  std::printf("box grasp: %s (%s), width %.4f, lift %.3f, cpu %.2f s for %.2f s\n", outcome_name(r.outcome), r.detail.c_str(),
              r.final_width_m, r.target_lift_m, r.cpu_s, r.simulated_s);
  EXPECT_EQ(r.outcome, GraspOutcome::kSuccess) << r.detail;
  // 4 cm box; the elastic-foundation layers let a 20 N squeeze sink the pads ~2.2 mm per side.
  EXPECT_GT(r.final_width_m, 0.028);
  EXPECT_LT(r.final_width_m, 0.0405);
  EXPECT_GT(r.target_lift_m, 0.08);
  EXPECT_EQ(r.fingers_on_target, 2);
  EXPECT_TRUE(r.touched_other_ids.empty());
}

// The step budget bounds a trial's work without touching the integration: the default budget
// gives the same trial as none, bit for bit; a budget below what the trial needs stops it where
// it stands (before the lift, so not a Success) and says so.
TEST_F(FloatingGrasp, GivenAStepBudgetThenATrialWithinItIsUnchangedAndOneBeyondItStopsAndSaysSo) {
  GraspTrialOptions unlimited;
  unlimited.max_integrator_steps = 0;
  const GraspCandidate grasp{top_down({0.5, 0.0, 0.025})};
  const GraspTrialResult free_run = run_floating_grasp_trial(scene, robot, grasp, unlimited);
  const GraspTrialResult budgeted = run_floating_grasp_trial(scene, robot, grasp);
  ASSERT_GT(free_run.integrator_steps, 130);  // at least one step per 10 ms tick
  EXPECT_LT(free_run.integrator_steps, GraspTrialOptions{}.max_integrator_steps);
  EXPECT_FALSE(budgeted.step_budget_hit);
  EXPECT_EQ(budgeted.integrator_steps, free_run.integrator_steps);
  EXPECT_EQ(budgeted.simulated_s, free_run.simulated_s);
  EXPECT_EQ(budgeted.final_width_m, free_run.final_width_m);
  EXPECT_EQ(budgeted.target_lift_m, free_run.target_lift_m);
  EXPECT_TRUE(budgeted.final_world_T_hand.matrix() == free_run.final_world_T_hand.matrix());

  GraspTrialOptions tight;
  tight.max_integrator_steps = free_run.integrator_steps / 3;
  const GraspTrialResult cut = run_floating_grasp_trial(scene, robot, grasp, tight);
  EXPECT_TRUE(cut.step_budget_hit);
  EXPECT_LT(cut.simulated_s, 0.9 * free_run.simulated_s);
  EXPECT_NE(cut.outcome, GraspOutcome::kSuccess);
  EXPECT_NE(cut.detail.find("step budget"), std::string::npos) << cut.detail;
}

TEST_F(FloatingGrasp, GivenAGraspInEmptySpaceThenFingersCloseOnNothing) {
  const GraspTrialResult r = run_floating_grasp_trial(scene, robot, {top_down({0.5, 0.2, 0.025})});
  EXPECT_EQ(r.outcome, GraspOutcome::kFail) << r.detail;
  EXPECT_LT(r.final_width_m, 0.003);
  EXPECT_EQ(r.fingers_on_target, 0);
  // Decided after closing (0.6 s): the lift is not simulated.
  EXPECT_LT(r.simulated_s, 0.65);
}

// Clutter: the target box with a neighbour 1 cm beside it and a box far away.
TEST_F(FloatingGrasp, GivenClutterThenTheTargetOnlyTrialMatchesTheFullSimulation) {
  scene.objects.push_back(box_at(1, {0.5, 0.05, 0.0005}));
  scene.objects.push_back(box_at(2, {0.5, 0.30, 0.0005}));
  const Pose good = top_down({0.5, 0.0, 0.025});
  const GraspTrialResult target_only = run_floating_grasp_trial(scene, robot, {good});
  GraspTrialOptions all;
  all.clutter = GraspTrialOptions::Clutter::kAllFree;
  const GraspTrialResult full = run_floating_grasp_trial(scene, robot, {good}, all);
  std::printf("clutter grasp: target-only %s lift %.4f cpu %.2f s; all free %s lift %.4f cpu %.2f s\n",
              outcome_name(target_only.outcome), target_only.target_lift_m, target_only.cpu_s, outcome_name(full.outcome),
              full.target_lift_m, full.cpu_s);
  EXPECT_EQ(target_only.outcome, GraspOutcome::kSuccess) << target_only.detail;
  EXPECT_EQ(full.outcome, GraspOutcome::kSuccess) << full.detail;
  // Target-only: the neighbour is a fixed obstacle, the far box is left out.
  EXPECT_EQ(target_only.free_objects, 1);
  EXPECT_EQ(target_only.support_objects, 1);
  EXPECT_EQ(full.free_objects, 3);
  EXPECT_NEAR(target_only.target_lift_m, full.target_lift_m, 0.005);
  EXPECT_NEAR(target_only.final_width_m, full.final_width_m, 0.002);
  ASSERT_EQ(target_only.final_world_T_object.size(), 3u);
  // The far box is left out: it ends where it was.
  EXPECT_TRUE(target_only.final_world_T_object[2].matrix() == scene.objects[2].world_T_object.matrix());
  // In the empty space between the neighbour and the far box the fingers close on nothing.
  const GraspTrialResult gap = run_floating_grasp_trial(scene, robot, {top_down({0.5, 0.175, 0.025})});
  EXPECT_EQ(gap.outcome, GraspOutcome::kFail) << gap.detail;
}

// A thin wall squeezed below the 3 mm "closed on nothing" width is still held: the fingers touch it.
TEST_F(FloatingGrasp, GivenAThinPlateThenFingersSqueezingItBelowThreeMillimetresStillHoldIt) {
  SceneObject plate = box_at(0, {0.5, 0.0, 0.0005});
  std::vector<robot::TriangleMesh> parts{robot::make_box_mesh({0.003, 0.05, 0.04}, 3)};
  for (auto& v : parts[0].vertices) v.z() += 0.02;
  plate.model.parts = parts;
  plate.model.render_mesh = parts[0];
  plate.model.mass_kg = 0.02;
  compute_mass_properties(parts, 0.02, &plate.model.com_m, &plate.model.inertia_com_kgm2);
  plate.model.bounding_radius_m = 0.033;
  Scene thin;
  thin.objects = {plate};
  thin.target_id = 0;
  // A 3 mm plate standing on the table; the fingers close across it.
  const GraspTrialResult r = run_floating_grasp_trial(thin, robot, {top_down({0.5, 0.0, 0.03}), preshape_opening(0.003)});
  std::printf("thin plate: %s (%s), closed %.4f, final %.4f, fingers on target %d\n", outcome_name(r.outcome), r.detail.c_str(),
              r.closed_width_m, r.final_width_m, r.fingers_on_target);
  EXPECT_EQ(r.fingers_on_target, 2);
  EXPECT_LT(r.final_width_m, 0.003);  // below the width that alone would say "nothing"
  EXPECT_EQ(r.outcome, GraspOutcome::kSuccess) << r.detail;
}

TEST_F(FloatingGrasp, GivenAPreshapedOpeningThenItMustClearTheObject) {
  EXPECT_DOUBLE_EQ(preshape_opening(0.04), 0.06);
  EXPECT_DOUBLE_EQ(preshape_opening(0.07), 0.08);  // at most the stroke
  EXPECT_DOUBLE_EQ(preshape_opening(0.0), 0.08);   // unknown width: full stroke
  const Pose grasp = top_down({0.5, 0.0, 0.025});
  const GraspTrialResult fits = run_floating_grasp_trial(scene, robot, {grasp, preshape_opening(0.04)});
  EXPECT_EQ(fits.outcome, GraspOutcome::kSuccess) << fits.detail;
  // Pre-shaped 6 cm around the 4 cm box: the same grasp as with the fingers wide open.
  const GraspTrialResult wide = run_floating_grasp_trial(scene, robot, {grasp});
  EXPECT_NEAR(fits.final_width_m, wide.final_width_m, 1e-3);
  EXPECT_THROW(run_floating_grasp_trial(scene, robot, {grasp, 0.0}), std::invalid_argument);
}

TEST_F(FloatingGrasp, GivenANonRigidPoseThenItThrows) {
  Pose bad = top_down({0.5, 0, 0.02});
  bad.linear() *= 1.5;
  EXPECT_THROW(run_floating_grasp_trial(scene, robot, {bad}), std::invalid_argument);
}

class ArmGrasp : public FloatingGrasp {
 protected:
  robot::RobotModel model = robot::RobotModel::from_urdf_file(std::string(AGDDS_ARM_SIM_MODELS_DIR) + "/panda_like.urdf");
  Eigen::VectorXd ready() const { return ready_configuration(model); }
};

TEST_F(ArmGrasp, GivenATopDownGraspOfTheBoxThenTheArmLiftsItLikeTheFloatingHand) {
  const GraspCandidate grasp{top_down({0.5, 0.0, 0.025})};
  const ArmGraspPlan plan = plan_arm_grasp(model, ready(), grasp);
  ASSERT_TRUE(plan.ok()) << plan.reason;
  EXPECT_DOUBLE_EQ(plan.q_pregrasp[model.q_index("panda_finger_joint1")], 0.04);  // full stroke by default
  const ArmGraspPlan preshaped = plan_arm_grasp(model, ready(), {grasp.world_T_tcp, 0.06});
  ASSERT_TRUE(preshaped.ok()) << preshaped.reason;
  EXPECT_DOUBLE_EQ(preshaped.q_pregrasp[model.q_index("panda_finger_joint2")], 0.03);
  EXPECT_DOUBLE_EQ(preshaped.approach.waypoints().back()[model.q_index("panda_finger_joint1")], 0.03);
  // The plan's ends are the pregrasp, grasp and lifted tcp poses.
  const int tcp = model.description().link_index("panda_tcp");
  EXPECT_LT((model.link_pose(plan.q_pregrasp, tcp).translation() - Eigen::Vector3d(0.5, 0, 0.075)).norm(), 1e-3);
  EXPECT_LT((model.link_pose(plan.approach.waypoints().back(), tcp).translation() - Eigen::Vector3d(0.5, 0, 0.025)).norm(), 1e-3);
  EXPECT_LT((model.link_pose(plan.lift.waypoints().back(), tcp).translation() - Eigen::Vector3d(0.5, 0, 0.125)).norm(), 1e-3);
  const GraspTrialResult arm = run_arm_grasp_trial(scene, model, plan, grasp);
  const GraspTrialResult floating = run_floating_grasp_trial(scene, robot, grasp);
  std::printf("arm box grasp: %s (%s), width %.4f, lift %.3f, tracking %.4f rad, cpu %.2f s for %.2f s (floating %.2f s)\n",
              outcome_name(arm.outcome), arm.detail.c_str(), arm.final_width_m, arm.target_lift_m, arm.max_tracking_error_rad,
              arm.cpu_s, arm.simulated_s, floating.cpu_s);
  EXPECT_EQ(arm.outcome, GraspOutcome::kSuccess) << arm.detail;
  EXPECT_EQ(arm.fingers_on_target, 2);
  // The same squeeze (measured 35.6 vs 35.5 mm).
  EXPECT_NEAR(arm.final_width_m, floating.final_width_m, 0.002);
  EXPECT_NEAR(arm.target_lift_m, floating.target_lift_m, 0.01);
  // The hand ends above the grasp, as planned.
  EXPECT_GT(arm.final_world_T_hand.translation().z(), 0.1);
}

TEST_F(ArmGrasp, GivenAGraspInEmptySpaceThenTheArmClosesOnNothing) {
  const GraspCandidate grasp{top_down({0.5, 0.2, 0.025})};
  const ArmGraspPlan plan = plan_arm_grasp(model, ready(), grasp);
  ASSERT_TRUE(plan.ok()) << plan.reason;
  const GraspTrialResult r = run_arm_grasp_trial(scene, model, plan, grasp);
  EXPECT_EQ(r.outcome, GraspOutcome::kFail) << r.detail;
  EXPECT_LT(r.final_width_m, 0.003);
}

TEST_F(ArmGrasp, GivenAGraspOutOfReachThenThereIsNoPlanAndItSaysWhy) {
  const ArmGraspPlan plan = plan_arm_grasp(model, ready(), {top_down({1.4, 0.0, 0.025})});
  EXPECT_FALSE(plan.ok());
  EXPECT_NE(plan.reason.find("pregrasp unreachable"), std::string::npos) << plan.reason;
  EXPECT_THROW(run_arm_grasp_trial(scene, model, plan, {top_down({1.4, 0.0, 0.025})}), std::invalid_argument);
}

}  // namespace
}  // namespace agdds::arm_sim
