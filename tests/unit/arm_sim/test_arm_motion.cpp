#include <gtest/gtest.h>

#include <cstdio>

#include "agdds/arm_sim/arm_motion.hpp"
#include "agdds/robot/inverse_kinematics.hpp"

namespace agdds::arm_sim {
namespace {

using geometry::Pose;

class ArmMotion : public ::testing::Test {
 protected:
  robot::RobotModel model = robot::RobotModel::from_urdf_file(std::string(AGDDS_ARM_SIM_MODELS_DIR) + "/panda_like.urdf");
  Eigen::VectorXd ready() const {  // fingers open
    Eigen::VectorXd q = ready_configuration(model);
    q[model.q_index("panda_finger_joint1")] = q[model.q_index("panda_finger_joint2")] = 0.04;
    return q;
  }
};

TEST_F(ArmMotion, GivenAMoveToACameraViewThenTheSimulatedArmEndsThereWithinAMilliradian) {
  const int camera = model.description().link_index("camera_link");
  Pose target = model.link_pose(ready(), camera);
  target.translation() += Eigen::Vector3d(0.1, 0.15, -0.1);
  robot::IkOptions ik;
  ik.initial_q = ready();
  const robot::IkResult goal = robot::solve_ik(model, camera, target, ik);
  ASSERT_TRUE(goal.reachable) << goal.reason;
  const robot::JointTrajectory traj = timed_joint_path(model, {ready(), goal.q});
  const ArmMotionResult r = simulate_arm_motion(model, traj);
  const Pose achieved = model.link_pose(r.q_final, camera);
  std::printf("move: %.2f s simulated (trajectory %.2f s) in %.3f s CPU (%.0fx real time); tracking error max %.2e, final %.2e rad; "
              "camera off by %.2e m\n",
              r.simulated_s, traj.duration(), r.cpu_s, r.simulated_s / r.cpu_s, r.max_tracking_error_rad,
              r.final_tracking_error_rad, (achieved.translation() - target.translation()).norm());
  EXPECT_NEAR(r.simulated_s, traj.duration() + ArmMotionOptions{}.settle_s, 0.011);
  EXPECT_LT(r.final_tracking_error_rad, 1e-3);
  EXPECT_LT(r.max_tracking_error_rad, 0.02);
  EXPECT_LT((achieved.translation() - target.translation()).norm(), 1e-3);
  // Fingers held open.
  EXPECT_NEAR(r.q_final[model.q_index("panda_finger_joint1")], 0.04, 1e-3);
  // Within the velocity limits at half speed.
  const Eigen::VectorXd peak = traj.peak_velocity(), vmax = robot::velocity_limits(model);
  for (int k = 0; k < 7; ++k) EXPECT_LE(peak[k], 0.5 * vmax[k] * 1.001);
}

TEST_F(ArmMotion, GivenAHoldThenGravityIsCompensated) {
  Eigen::VectorXd stretched = ready();
  stretched[model.q_index("panda_joint2")] = 1.2;  // reaching far out: large gravity torques
  stretched[model.q_index("panda_joint4")] = -0.3;
  const robot::JointTrajectory hold({stretched}, 1.0);
  const ArmMotionResult r = simulate_arm_motion(model, hold);
  EXPECT_LT((r.q_final - stretched).head(7).cwiseAbs().maxCoeff(), 1e-3);
}

TEST_F(ArmMotion, GivenAWrongSizeThenItThrows) {
  EXPECT_THROW(simulate_arm_motion(model, robot::JointTrajectory({Eigen::VectorXd::Zero(3)}, 1.0)), std::invalid_argument);
}

}  // namespace
}  // namespace agdds::arm_sim
