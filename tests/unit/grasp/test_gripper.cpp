// The gripper constants are arm_sim's hand (read from the URDF), the tcp frame has approach z and
// closing x, and the 30 query points lie on the palm and the fully opened fingers.

#include <gtest/gtest.h>

#include "agdds/grasp/gripper.hpp"
#include "agdds/robot/robot_description.hpp"

namespace agdds::grasp {
namespace {

using G = PandaLikeGripper;

TEST(Gripper, ConstantsAreThoseOfTheArmSimUrdf) {
  const robot::RobotDescription r = robot::parse_urdf_file(AGDDS_ARM_URDF);
  const auto& tcp_joint = r.joints[r.joint_index("panda_tcp_joint")];
  EXPECT_NEAR(tcp_joint.parent_T_joint.translation().z(), G::kHandToTcpM, 1e-12);
  const auto& finger_joint = r.joints[r.joint_index("panda_finger_joint1")];
  EXPECT_NEAR(finger_joint.upper, G::kFingerStrokeM, 1e-12);
  EXPECT_NEAR(finger_joint.parent_T_joint.translation().z() - G::kHandToTcpM, G::kFingerBaseZM, 1e-12);
  EXPECT_NEAR(finger_joint.axis.x(), 1.0, 1e-12);  // fingers close along x
  const auto& finger = r.links[r.link_index("panda_leftfinger")].collisions.at(0);
  EXPECT_NEAR(finger.size_m.x(), G::kFingerThicknessM, 1e-12);
  EXPECT_NEAR(finger.size_m.y(), G::kFingerWidthM, 1e-12);
  EXPECT_NEAR(finger.size_m.z(), G::kFingerLengthM, 1e-12);
  EXPECT_NEAR(finger.link_T_shape.translation().z(), 0.5 * G::kFingerLengthM, 1e-12);
  const auto& palm = r.links[r.link_index("panda_hand")].collisions.at(0);
  EXPECT_NEAR(palm.size_m.x(), G::kPalmSizeXM, 1e-12);
  EXPECT_NEAR(palm.size_m.z(), G::kPalmSizeZM, 1e-12);
  EXPECT_NEAR(palm.link_T_shape.translation().z() - G::kHandToTcpM, G::kPalmCentreZM, 1e-12);
}

TEST(Gripper, TcpFrameHasApproachZAndClosingX) {
  const Pose g = make_tcp_frame(Eigen::Vector3d(0.5, 0, 0.1), Eigen::Vector3d(0, 0, -2), Eigen::Vector3d(1, 0, 0.3));
  EXPECT_LT((approach_axis(g) - Eigen::Vector3d(0, 0, -1)).norm(), 1e-12);
  EXPECT_LT((closing_axis(g) - Eigen::Vector3d(1, 0, 0)).norm(), 1e-12);
  EXPECT_NEAR(g.linear().determinant(), 1.0, 1e-12);
  EXPECT_THROW(make_tcp_frame(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitZ()),
               std::invalid_argument);
}

TEST(Gripper, ThirtyQueryPointsOnPalmFingersAndBetweenTheFingers) {
  const Eigen::Matrix3Xd& q = gripper_query_points_tcp();
  ASSERT_EQ(q.cols(), 30);
  int palm = 0, finger = 0, between = 0;
  for (int i = 0; i < q.cols(); ++i) {
    const Eigen::Vector3d p = q.col(i);
    const bool in_palm = std::abs(p.x()) <= 0.5 * G::kPalmSizeXM && std::abs(p.y()) <= 0.5 * G::kPalmSizeYM &&
                         std::abs(p.z() - G::kPalmCentreZM) <= 0.5 * G::kPalmSizeZM + 1e-12;
    const double ax = std::abs(p.x());
    const bool on_finger = ax >= G::kFingerStrokeM - 1e-12 && ax <= G::kFingerStrokeM + G::kFingerThicknessM + 1e-12 &&
                           std::abs(p.y()) <= 0.5 * G::kFingerWidthM && p.z() >= G::kFingerBaseZM &&
                           p.z() <= G::kFingerBaseZM + G::kFingerLengthM;
    const bool on_axis = p.head<2>().norm() == 0.0 && p.z() > G::kFingerBaseZM;
    palm += in_palm && !on_finger;
    finger += on_finger;
    between += on_axis;
  }
  EXPECT_EQ(palm, 8);
  EXPECT_EQ(finger, 20);
  EXPECT_EQ(between, 2);
}

}  // namespace
}  // namespace agdds::grasp
