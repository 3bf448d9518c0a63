#include <gtest/gtest.h>

#include <cmath>

#include "agdds/robot/robot_description.hpp"

namespace agdds::robot {
namespace {

// Two links and one prismatic joint along y, with an inertial frame rotated 90 deg about z.
const char* kSliderUrdf = R"(<?xml version="1.0"?>
<robot name="slider">
  <link name="base">
    <inertial><origin xyz="0 0 0.05"/><mass value="2.0"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.03"/></inertial>
    <collision><geometry><box size="0.2 0.2 0.1"/></geometry></collision>
  </link>
  <link name="carriage">
    <inertial><origin xyz="0 0 0" rpy="0 0 1.5707963267948966"/><mass value="0.5"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.003"/></inertial>
    <collision><origin xyz="0 0 0.01"/><geometry><cylinder radius="0.02" length="0.04"/></geometry></collision>
  </link>
  <joint name="slide" type="prismatic">
    <parent link="base"/><child link="carriage"/>
    <origin xyz="0.1 0 0.2" rpy="0 0 0"/><axis xyz="0 2 0"/>
    <limit lower="-0.1" upper="0.3" effort="50" velocity="0.5"/>
  </joint>
</robot>)";

TEST(RobotDescription, GivenTheSliderUrdfThenLinksJointAndInertialsAreRead) {
  const RobotDescription d = parse_urdf_string(kSliderUrdf);
  ASSERT_EQ(d.links.size(), 2u);
  ASSERT_EQ(d.joints.size(), 1u);
  EXPECT_EQ(d.links[0].name, "base");
  EXPECT_EQ(d.links[1].parent_joint, 0);
  EXPECT_EQ(d.joints[0].type, JointType::kPrismatic);
  EXPECT_TRUE(d.joints[0].axis.isApprox(Eigen::Vector3d::UnitY()));  // normalised
  EXPECT_DOUBLE_EQ(d.joints[0].lower, -0.1);
  EXPECT_DOUBLE_EQ(d.joints[0].upper, 0.3);
  EXPECT_DOUBLE_EQ(d.total_mass_kg(), 2.5);
  // The inertial frame is turned 90 deg about z, so ixx and iyy swap in link axes.
  EXPECT_NEAR(d.links[1].inertia_com_kgm2(0, 0), 0.002, 1e-12);
  EXPECT_NEAR(d.links[1].inertia_com_kgm2(1, 1), 0.001, 1e-12);
  EXPECT_NEAR(d.links[1].inertia_com_kgm2(2, 2), 0.003, 1e-12);
  ASSERT_EQ(d.links[1].collisions.size(), 1u);
  EXPECT_EQ(d.links[1].collisions[0].kind, Shape::Kind::kCylinder);
}

TEST(RobotDescription, GivenTheArmUrdfThenItHasSevenRevoluteAndTwoFingerJoints) {
  const RobotDescription d = parse_urdf_file(AGDDS_ARM_URDF);
  int revolute = 0, prismatic = 0, fixed = 0;
  for (const auto& j : d.joints) {
    revolute += j.type == JointType::kRevolute;
    prismatic += j.type == JointType::kPrismatic;
    fixed += j.type == JointType::kFixed;
  }
  EXPECT_EQ(revolute, 7);
  EXPECT_EQ(prismatic, 2);
  EXPECT_EQ(fixed, 4);  // flange, hand, tcp, camera
  EXPECT_EQ(d.links.size(), 14u);
  EXPECT_EQ(d.links[0].name, "panda_link0");
  EXPECT_NEAR(d.total_mass_kg(), 2.8 + 4.97 + 0.646 + 3.228 + 3.587 + 1.226 + 1.666 + 0.735 + 0.73 + 2 * 0.015 + 0.05, 1e-9);
  for (int i = 1; i <= 7; ++i)
    EXPECT_TRUE(d.joints[d.joint_index("panda_joint" + std::to_string(i))].axis.isApprox(Eigen::Vector3d::UnitZ()));
  const JointDescription& j4 = d.joints[d.joint_index("panda_joint4")];
  EXPECT_DOUBLE_EQ(j4.lower, -3.0718);
  EXPECT_DOUBLE_EQ(j4.upper, -0.0698);
  const JointDescription& f1 = d.joints[d.joint_index("panda_finger_joint1")];
  EXPECT_DOUBLE_EQ(f1.upper, 0.04);
  EXPECT_FALSE(d.links[d.link_index("panda_hand")].collisions.empty());
}

TEST(RobotDescription, GivenBadInputThenTheReasonIsThrown) {
  EXPECT_THROW(parse_urdf_string("<robot name='x'><link name='a'/>"), std::runtime_error);
  EXPECT_THROW(parse_urdf_file("/nonexistent/robot.urdf"), std::runtime_error);
  const char* mesh = R"(<robot name="m"><link name="a"><collision><geometry><mesh filename="a.stl"/></geometry></collision></link></robot>)";
  EXPECT_THROW(parse_urdf_string(mesh), std::runtime_error);
  const RobotDescription d = parse_urdf_string(kSliderUrdf);
  EXPECT_THROW(d.link_index("nope"), std::out_of_range);
}

}  // namespace
}  // namespace agdds::robot
