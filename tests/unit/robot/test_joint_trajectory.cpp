#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "agdds/robot/joint_trajectory.hpp"
#include "agdds/robot/robot_model.hpp"

namespace agdds::robot {
namespace {

Eigen::VectorXd vec(std::initializer_list<double> v) {
  Eigen::VectorXd out(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double x : v) out[i++] = x;
  return out;
}

TEST(JointTrajectory, GivenQuinticTimingThenItStartsAndEndsAtRestAtTheWaypoints) {
  const JointTrajectory traj({vec({0, 0}), vec({1, -2})}, 2.0);
  const auto start = traj.at(0), end = traj.at(2.0), mid = traj.at(1.0);
  EXPECT_TRUE(start.q.isApprox(vec({0, 0})));
  EXPECT_TRUE(end.q.isApprox(vec({1, -2})));
  EXPECT_DOUBLE_EQ(start.qd.norm(), 0.0);
  EXPECT_DOUBLE_EQ(end.qd.norm(), 0.0);
  EXPECT_NEAR(mid.q[0], 0.5, 1e-12);
  // Peak velocity of the quintic at mid-time: 1.875 * distance / duration.
  EXPECT_NEAR(mid.qd[1], -2.0 * 1.875 / 2.0, 1e-12);
  // Before the start and after the end it holds still.
  EXPECT_TRUE(traj.at(-1).q.isApprox(vec({0, 0})));
  EXPECT_TRUE(traj.at(5).q.isApprox(vec({1, -2})));
  EXPECT_DOUBLE_EQ(traj.at(5).qd.norm(), 0.0);
}

TEST(JointTrajectory, GivenSamplesThenVelocityAndAccelerationAreTheDerivativesOfPosition) {
  const JointTrajectory traj({vec({0, 0, 0}), vec({0.3, 0.1, -0.2}), vec({0.5, 0.6, -0.2})}, 1.5);
  const double h = 1e-6;
  for (double t : {0.2, 0.6, 1.1, 1.3}) {  // away from the corner at the middle waypoint
    const auto a = traj.at(t - h), b = traj.at(t + h), c = traj.at(t);
    const Eigen::VectorXd qd_fd = (b.q - a.q) / (2 * h);
    EXPECT_LT((qd_fd - c.qd).norm(), 1e-6) << "t " << t;
    const Eigen::VectorXd qdd_fd = (b.qd - a.qd) / (2 * h);
    EXPECT_LT((qdd_fd - c.qdd).norm(), 1e-4) << "t " << t;
  }
}

TEST(JointTrajectory, GivenWaypointsThenThePathPassesThroughEachOfThem) {
  const std::vector<Eigen::VectorXd> w = {vec({0, 0}), vec({1, 0}), vec({1, 3})};
  const JointTrajectory traj(w, 4.0, JointTrajectory::Timing::kLinear);
  // Lengths 1 and 3 (largest joint change): the corner is a quarter of the way, at t = 1 s.
  EXPECT_TRUE(traj.at(1.0).q.isApprox(vec({1, 0})));
  EXPECT_NEAR(traj.at(0.5).qd[0], 1.0, 1e-12);  // constant speed: 4 units in 4 s
  EXPECT_NEAR(traj.at(3.0).qd[1], 1.0, 1e-12);
}

TEST(JointTrajectory, GivenLimitsThenTheQuinticDurationKeepsEveryJointWithinThem) {
  const std::vector<Eigen::VectorXd> w = {vec({0, 0}), vec({2.0, 0.5}), vec({2.5, -1.0})};
  const Eigen::VectorXd vmax = vec({1.0, 0.5});
  const double amax = 3.0;
  const double T = JointTrajectory::quintic_duration(w, vmax, amax, 0.1);
  const JointTrajectory traj(w, T);
  const Eigen::VectorXd peak = traj.peak_velocity();
  EXPECT_LE(peak[0], vmax[0] * (1 + 1e-3));
  EXPECT_LE(peak[1], vmax[1] * (1 + 1e-3));
  // Tight: one of the limits is reached.
  EXPECT_GT(std::max(peak[0] / vmax[0], peak[1] / vmax[1]), 0.98);
  double peak_acc = 0;
  for (int k = 0; k <= 1000; ++k) peak_acc = std::max(peak_acc, traj.at(T * k / 1000.0).qdd.cwiseAbs().maxCoeff());
  EXPECT_LE(peak_acc, amax * (1 + 1e-3));
  EXPECT_DOUBLE_EQ(JointTrajectory::quintic_duration({vec({1, 1})}, vmax, amax, 0.25), 0.25);
}

TEST(JointTrajectory, GivenOneWaypointThenItHolds) {
  const JointTrajectory traj({vec({0.2, -0.1})}, 1.0);
  EXPECT_TRUE(traj.at(0.5).q.isApprox(vec({0.2, -0.1})));
  EXPECT_DOUBLE_EQ(traj.at(0.5).qd.norm(), 0.0);
}

TEST(JointTrajectory, GivenBadInputThenItThrows) {
  EXPECT_THROW(JointTrajectory({}, 1.0), std::invalid_argument);
  EXPECT_THROW(JointTrajectory({vec({0}), vec({0, 1})}, 1.0), std::invalid_argument);
  EXPECT_THROW(JointTrajectory({vec({0}), vec({NAN})}, 1.0), std::invalid_argument);
  EXPECT_THROW(JointTrajectory({vec({0}), vec({1})}, 0.0), std::invalid_argument);
}

TEST(JointTrajectory, GivenTheArmThenVelocityLimitsComeFromTheUrdf) {
  const RobotModel model = RobotModel::from_urdf_file(AGDDS_ARM_URDF);
  const Eigen::VectorXd v = velocity_limits(model);
  ASSERT_EQ(v.size(), model.dof());
  EXPECT_DOUBLE_EQ(v[model.q_index("panda_joint1")], 2.175);
  EXPECT_DOUBLE_EQ(v[model.q_index("panda_joint7")], 2.61);
}

}  // namespace
}  // namespace agdds::robot
