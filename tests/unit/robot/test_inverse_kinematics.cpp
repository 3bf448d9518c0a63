#include <gtest/gtest.h>

#include <cmath>

#include "agdds/robot/inverse_kinematics.hpp"

namespace agdds::robot {
namespace {

class ArmIk : public ::testing::Test {
 protected:
  RobotModel model = RobotModel::from_urdf_file(AGDDS_ARM_URDF);
  int tcp = model.description().link_index("panda_tcp");
};

TEST_F(ArmIk, GivenAPoseOfAKnownConfigurationThenFkOfTheSolutionReachesIt) {
  Eigen::VectorXd q_true(9);
  q_true << 0.4, 0.3, -0.2, -2.1, 0.1, 2.3, 0.9, 0.04, 0.04;
  const Pose target = model.link_pose(q_true, tcp);
  IkOptions o;
  o.initial_q = model.neutral_q();
  const IkResult r = solve_ik(model, tcp, target, o);
  ASSERT_TRUE(r.reachable) << r.reason;
  EXPECT_TRUE(model.within_limits(r.q));
  const Pose reached = model.link_pose(r.q, tcp);
  EXPECT_LT((reached.translation() - target.translation()).norm(), 1e-4);
  EXPECT_LT(geometry::rotation_distance_rad(reached, target), 1e-3);
  EXPECT_DOUBLE_EQ(r.q[7], o.initial_q[7]);  // fingers are not part of the chain
}

TEST_F(ArmIk, GivenTopDownGraspPosesOverTheTableThenTheyAreReachable) {
  for (double x : {0.35, 0.5, 0.6}) {
    for (double y : {-0.15, 0.0, 0.15}) {
      Pose target = Pose::Identity();
      target.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
      target.translation() = Eigen::Vector3d(x, y, 0.05);
      const IkResult r = solve_ik(model, tcp, target);
      EXPECT_TRUE(r.reachable) << x << " " << y << ": " << r.reason;
    }
  }
}

TEST_F(ArmIk, GivenAPoseOutOfReachThenUnreachableWithAReason) {
  Pose far = Pose::Identity();
  far.translation() = Eigen::Vector3d(1.5, 0.0, 0.4);
  const IkResult r = solve_ik(model, tcp, far);
  EXPECT_FALSE(r.reachable);
  EXPECT_NE(r.reason.find("reach"), std::string::npos) << r.reason;

  // Inside the reach bound but above the arm's straight-up height with the hand pointing down.
  Pose inside = Pose::Identity();
  inside.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  inside.translation() = Eigen::Vector3d(0.0, 0.0, 1.25);
  IkOptions o;
  o.random_seeds = 4;
  const IkResult r2 = solve_ik(model, tcp, inside, o);
  EXPECT_FALSE(r2.reachable);
  EXPECT_NE(r2.reason.find("no configuration"), std::string::npos) << r2.reason;
  EXPECT_TRUE(model.within_limits(r2.q));
}

TEST_F(ArmIk, GivenANonRigidTargetThenItThrows) {
  Pose bad = Pose::Identity();
  bad.linear() *= 2.0;
  EXPECT_THROW(solve_ik(model, tcp, bad), std::invalid_argument);
  Pose nan = Pose::Identity();
  nan.translation().x() = std::nan("");
  EXPECT_THROW(solve_ik(model, tcp, nan), std::invalid_argument);
}

}  // namespace
}  // namespace agdds::robot
