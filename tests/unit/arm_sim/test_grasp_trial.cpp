#include <gtest/gtest.h>

#include <cstdio>

#include "agdds/arm_sim/grasp_trial.hpp"

namespace agdds::arm_sim {
namespace {

// One 4 cm box on the table at the workspace centre, the target.
Scene single_box_scene() {
  Scene s;
  s.kind = "test";
  SceneObject box;
  box.id = 0;
  std::vector<robot::TriangleMesh> parts{robot::make_box_mesh({0.04, 0.04, 0.04}, 3)};
  for (auto& v : parts[0].vertices) v.z() += 0.02;  // origin on the bottom face
  box.model.parts = parts;
  box.model.render_mesh = parts[0];
  box.model.mass_kg = 0.1;
  box.model.friction = 0.9;
  compute_mass_properties(parts, 0.1, &box.model.com_m, &box.model.inertia_com_kgm2);
  box.model.bounds_centre_m = Eigen::Vector3d(0, 0, 0.02);
  box.model.bounding_radius_m = 0.035;
  box.world_T_object.translation() = Eigen::Vector3d(0.5, 0.0, 0.0005);
  s.objects.push_back(box);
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
  // 4 cm box; the elastic-foundation layers let a 20 N squeeze sink the pads ~3.5 mm per side.
  EXPECT_GT(r.final_width_m, 0.028);
  EXPECT_LT(r.final_width_m, 0.0405);
  EXPECT_GT(r.target_lift_m, 0.08);
}

TEST_F(FloatingGrasp, GivenAGraspInEmptySpaceThenFingersCloseOnNothing) {
  const GraspTrialResult r = run_floating_grasp_trial(scene, robot, {top_down({0.5, 0.2, 0.025})});
  EXPECT_EQ(r.outcome, GraspOutcome::kFail) << r.detail;
  EXPECT_LT(r.final_width_m, 0.003);
}

TEST_F(FloatingGrasp, GivenANonRigidPoseThenItThrows) {
  Pose bad = top_down({0.5, 0, 0.02});
  bad.linear() *= 1.5;
  EXPECT_THROW(run_floating_grasp_trial(scene, robot, {bad}), std::invalid_argument);
}

}  // namespace
}  // namespace agdds::arm_sim
