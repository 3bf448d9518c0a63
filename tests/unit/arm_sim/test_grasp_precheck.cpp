#include <gtest/gtest.h>

#include "agdds/arm_sim/grasp_precheck.hpp"
#include "agdds/arm_sim/object_library.hpp"

namespace agdds::arm_sim {
namespace {

SceneObject box_at(int id, const Eigen::Vector3d& position, double side_m = 0.04) {
  SceneObject box;
  box.id = id;
  std::vector<robot::TriangleMesh> parts{robot::make_box_mesh({side_m, side_m, side_m}, 3)};
  for (auto& v : parts[0].vertices) v.z() += 0.5 * side_m;  // origin on the bottom face
  box.model.parts = parts;
  box.model.render_mesh = parts[0];
  box.model.bounds_centre_m = Eigen::Vector3d(0, 0, 0.5 * side_m);
  box.model.bounding_radius_m = 0.9 * side_m;
  box.world_T_object.translation() = position;
  return box;
}

Pose top_down(const Eigen::Vector3d& tcp) {
  Pose T = Pose::Identity();
  T.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  T.translation() = tcp;
  return T;
}

class HandPrecheck : public ::testing::Test {
 protected:
  robot::RobotDescription robot = robot::parse_urdf_file(std::string(AGDDS_ARM_SIM_MODELS_DIR) + "/panda_like.urdf");
  Scene scene = [] {
    Scene s;
    s.objects.push_back(box_at(0, {0.5, 0.0, 0.0}));
    s.objects.push_back(box_at(1, {0.5, 0.12, 0.0}));
    s.target_id = 0;
    return s;
  }();
};

TEST_F(HandPrecheck, GivenAnOpenHandAroundTheBoxThenItIsClear) {
  const HandClearanceCheck check(scene, robot);
  EXPECT_EQ(check.check({top_down({0.5, 0.0, 0.025}), 0.06}), "");
}

TEST_F(HandPrecheck, GivenFingersOpenedNarrowerThanTheBoxThenAFingerIsInsideIt) {
  const HandClearanceCheck check(scene, robot);
  // 2 cm opening around a 4 cm box: each finger starts 1 cm inside it at the grasp pose.
  const std::string why = check.check({top_down({0.5, 0.0, 0.025}), 0.02});
  EXPECT_NE(why.find("at the grasp pose"), std::string::npos) << why;
  EXPECT_NE(why.find("inside object 0"), std::string::npos) << why;
}

TEST_F(HandPrecheck, GivenAFingerInTheNeighbourThenTheNeighbourIsNamed) {
  const HandClearanceCheck check(scene, robot);
  // Fully open around x = 0.46: the finger at +4 cm lands in the middle of the neighbour at y = 0.12.
  const std::string why = check.check({top_down({0.46, 0.12, 0.025}), 0.08});
  EXPECT_NE(why.find("inside object 1"), std::string::npos) << why;
}

TEST_F(HandPrecheck, GivenAnApproachFromBelowThenTheHandIsUnderTheTable) {
  const HandClearanceCheck check(scene, robot);
  Pose from_below = Pose::Identity();  // approach axis +z: the hand sits below the tcp
  from_below.translation() = Eigen::Vector3d(0.3, -0.2, 0.02);
  const std::string why = check.check({from_below, 0.08});
  EXPECT_NE(why.find("below the table top"), std::string::npos) << why;
}

TEST_F(HandPrecheck, BadInputIsRefused) {
  const HandClearanceCheck check(scene, robot);
  Pose nan_pose = top_down({0.5, 0.0, 0.025});
  nan_pose.translation().x() = std::nan("");
  EXPECT_THROW(check.check({nan_pose, 0.06}), std::invalid_argument);
  EXPECT_THROW(check.check({top_down({0.5, 0.0, 0.025}), 0.0}), std::invalid_argument);
}

// The dataset's rule in one place (the dataset, the evaluation and the label-resolution tool use
// it): a blocked hand fails without a trial; a clear one gets the floating trial's outcome.
TEST_F(HandPrecheck, LabelGraspRunsTheTrialOnlyWhenTheHandIsClear) {
  for (SceneObject& o : scene.objects) {
    o.model.mass_kg = 0.1;
    compute_mass_properties(o.model.parts, o.model.mass_kg, &o.model.com_m, &o.model.inertia_com_kgm2);
  }
  const HandClearanceCheck check(scene, robot);
  const GraspTrialOptions trial;
  const GraspLabel blocked = label_grasp(scene, robot, check, trial, {top_down({0.5, 0.0, 0.025}), 0.02});
  EXPECT_FALSE(blocked.trial.has_value());
  EXPECT_EQ(blocked.outcome, GraspOutcome::kFail);
  EXPECT_NE(blocked.blocked.find("inside object 0"), std::string::npos) << blocked.blocked;

  const GraspCandidate clear{top_down({0.5, 0.0, 0.025}), 0.06};
  const GraspLabel label = label_grasp(scene, robot, check, trial, clear);
  ASSERT_TRUE(label.trial.has_value());
  EXPECT_EQ(label.blocked, "");
  EXPECT_EQ(label.outcome, label.trial->outcome);
  EXPECT_EQ(label.outcome, run_floating_grasp_trial(scene, robot, clear, trial).outcome) << label.trial->detail;
  // A reason the caller computed is trusted: no trial either.
  EXPECT_FALSE(label_checked_grasp(scene, robot, trial, clear, "given").trial.has_value());
}

}  // namespace
}  // namespace agdds::arm_sim
