#include <gtest/gtest.h>

#include <cmath>

#include "agdds/robot/robot_model.hpp"

namespace agdds::robot {
namespace {

Eigen::Matrix3d rx(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).toRotationMatrix(); }
Eigen::Matrix3d rz(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix(); }

class ArmModel : public ::testing::Test {
 protected:
  RobotModel model = RobotModel::from_urdf_file(AGDDS_ARM_URDF);
};

TEST_F(ArmModel, HasNineMovingJointsInUrdfOrder) {
  EXPECT_EQ(model.dof(), 9);
  EXPECT_EQ(model.q_index("panda_joint1"), 0);
  EXPECT_EQ(model.q_index("panda_joint7"), 6);
  EXPECT_THROW(model.q_index("panda_hand_joint"), std::out_of_range);
  EXPECT_EQ(model.chain_q_indices(model.description().link_index("panda_tcp")).size(), 7u);
  EXPECT_TRUE(model.within_limits(model.neutral_q()));
}

// At q = 0 the Panda is straight up: flange at (0.088, 0, 0.333 + 0.316 + 0.384 - 0.107), z down.
TEST_F(ArmModel, GivenZeroConfigurationThenFlangeAndTcpAreWhereTheKinematicsSay) {
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(9);
  const Pose flange = model.link_pose(q, "panda_link8");
  EXPECT_TRUE(flange.translation().isApprox(Eigen::Vector3d(0.088, 0, 0.926), 1e-9));
  EXPECT_TRUE(flange.linear().isApprox(rx(M_PI), 1e-9));
  const Pose tcp = model.link_pose(q, "panda_tcp");
  EXPECT_TRUE(tcp.translation().isApprox(Eigen::Vector3d(0.088, 0, 0.926 - 0.1034), 1e-9));
  EXPECT_TRUE(tcp.linear().isApprox(rx(M_PI) * rz(-M_PI / 4), 1e-9));
}

TEST_F(ArmModel, GivenJointOneAtNinetyDegreesThenTheFlangeTurnsAboutZ) {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(9);
  q[0] = M_PI / 2;
  EXPECT_TRUE(model.link_pose(q, "panda_link8").translation().isApprox(Eigen::Vector3d(0, 0.088, 0.926), 1e-9));
}

// Product of the URDF joint transforms written out independently of the loader.
TEST_F(ArmModel, GivenAGeneralConfigurationThenFkMatchesTheProductOfJointTransforms) {
  Eigen::VectorXd q(9);
  q << 0.3, -0.5, 0.2, -2.0, 0.4, 1.8, -0.6, 0.02, 0.03;
  const double xyz[7][3] = {{0, 0, 0.333}, {0, 0, 0}, {0, -0.316, 0}, {0.0825, 0, 0}, {-0.0825, 0.384, 0}, {0, 0, 0}, {0.088, 0, 0}};
  const double roll[7] = {0, -M_PI / 2, M_PI / 2, M_PI / 2, -M_PI / 2, M_PI / 2, M_PI / 2};
  Pose T = Pose::Identity();
  for (int i = 0; i < 7; ++i) {
    Pose J = Pose::Identity();
    J.translation() = Eigen::Vector3d(xyz[i][0], xyz[i][1], xyz[i][2]);
    J.linear() = rx(roll[i]) * rz(q[i]);
    T = T * J;
  }
  Pose flange = Pose::Identity();
  flange.translation().z() = 0.107;
  T = T * flange;
  const Pose fk = model.link_pose(q, "panda_link8");
  EXPECT_TRUE(fk.matrix().isApprox(T.matrix(), 1e-9)) << fk.matrix() << "\nvs\n" << T.matrix();
  // Left finger: hand frame turned -45 deg, finger origin at z 0.0584, moving along +x.
  Pose hand = T;
  hand.linear() = hand.linear() * rz(-M_PI / 4);
  const Eigen::Vector3d finger = hand * Eigen::Vector3d(q[7], 0, 0.0584);
  EXPECT_TRUE(model.link_pose(q, "panda_leftfinger").translation().isApprox(finger, 1e-9));
}

TEST_F(ArmModel, GivenAConfigurationThenTheJacobianMatchesFiniteDifferences) {
  Eigen::VectorXd q(9);
  q << 0.1, 0.4, -0.3, -1.9, 0.2, 2.1, 0.5, 0.01, 0.01;
  const int link = model.description().link_index("panda_tcp");
  const Eigen::MatrixXd J = model.link_jacobian(q, link);
  const double h = 1e-6;
  for (int i = 0; i < 9; ++i) {
    Eigen::VectorXd qp = q, qm = q;
    qp[i] += h;
    qm[i] -= h;
    const Pose a = model.link_pose(qp, link), b = model.link_pose(qm, link);
    const Eigen::Vector3d v = (a.translation() - b.translation()) / (2 * h);
    const Eigen::Vector3d w = geometry::so3_log(a.linear() * b.linear().transpose()) / (2 * h);
    EXPECT_TRUE(J.col(i).head<3>().isApprox(v, 1e-5) || (J.col(i).head<3>() - v).norm() < 1e-7) << "column " << i;
    EXPECT_LT((J.col(i).tail<3>() - w).norm(), 1e-6) << "column " << i;
  }
}

TEST_F(ArmModel, GivenAWrongSizedConfigurationThenItThrows) {
  EXPECT_THROW(model.link_pose(Eigen::VectorXd::Zero(3), 1), std::invalid_argument);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(9);
  q[2] = std::nan("");
  EXPECT_THROW(model.link_pose(q, 1), std::invalid_argument);
}

TEST(SliderModel, GivenTheSliderRobotThenTheCarriageMovesAlongTheUrdfAxis) {
  const char* urdf = R"(<robot name="s">
    <link name="base"><inertial><mass value="1"/><inertia ixx="1e-3" ixy="0" ixz="0" iyy="1e-3" iyz="0" izz="1e-3"/></inertial></link>
    <link name="carriage"><inertial><mass value="0.5"/><inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial></link>
    <joint name="slide" type="prismatic"><parent link="base"/><child link="carriage"/>
      <origin xyz="0.1 0 0.2" rpy="0 0 0.5"/><axis xyz="0 1 0"/><limit lower="-0.1" upper="0.3" effort="1" velocity="1"/></joint>
  </robot>)";
  const RobotModel m(parse_urdf_string(urdf));
  ASSERT_EQ(m.dof(), 1);
  Eigen::VectorXd q(1);
  q << 0.3;
  const Pose p = m.link_pose(q, "carriage");
  // Axis y of the joint frame, which is turned 0.5 rad about z.
  const Eigen::Vector3d expected = Eigen::Vector3d(0.1, 0, 0.2) + rz(0.5) * Eigen::Vector3d(0, 0.3, 0);
  EXPECT_TRUE(p.translation().isApprox(expected, 1e-12));
  EXPECT_TRUE(p.linear().isApprox(rz(0.5), 1e-12));
}

}  // namespace
}  // namespace agdds::robot
