#pragma once
// A robot as read from URDF, in plain Eigen types: links with mass properties and primitive
// shapes, joints with frames, axes and limits. Independent of urdfdom and Simbody so that any
// service can inspect a model without pulling in either.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "agdds/geometry/se3.hpp"

namespace agdds::robot {

using geometry::Pose;

/// A primitive shape attached to a link (URDF <collision> or <visual>).
struct Shape {
  enum class Kind { kBox, kCylinder, kSphere };
  Kind kind = Kind::kBox;
  /// kBox: full extents (x, y, z); kCylinder: (radius, length along local z, 0);
  /// kSphere: (radius, 0, 0). Metres.
  Eigen::Vector3d size_m = Eigen::Vector3d::Zero();
  Pose link_T_shape = Pose::Identity();
  Eigen::Vector4d rgba = Eigen::Vector4d(0.7, 0.7, 0.7, 1.0);  ///< material colour (visuals)
};

struct LinkDescription {
  std::string name;
  double mass_kg = 0.0;  ///< 0 for links without <inertial>
  Eigen::Vector3d com_m = Eigen::Vector3d::Zero();  ///< centre of mass in the link frame
  /// Inertia about the centre of mass, expressed in link-frame axes (the URDF inertial frame's
  /// rotation already applied), kg m^2.
  Eigen::Matrix3d inertia_com_kgm2 = Eigen::Matrix3d::Zero();
  std::vector<Shape> collisions;
  std::vector<Shape> visuals;
  int parent_joint = -1;  ///< index into RobotDescription::joints, -1 for the root
};

enum class JointType { kRevolute, kContinuous, kPrismatic, kFixed };

struct JointDescription {
  std::string name;
  JointType type = JointType::kFixed;
  int parent_link = -1;
  int child_link = -1;
  /// Joint frame in the parent link frame; the child link frame coincides with the joint frame
  /// at q = 0 (URDF convention).
  Pose parent_T_joint = Pose::Identity();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();  ///< unit axis in the joint frame
  double lower = 0.0, upper = 0.0;  ///< rad or m; +-inf for continuous joints
  double effort = 0.0;              ///< N m or N, 0 when not given
  double velocity = 0.0;            ///< rad/s or m/s, 0 when not given
  double damping = 0.0;             ///< N m s/rad or N s/m
  bool moves() const { return type != JointType::kFixed; }
};

struct RobotDescription {
  std::string name;
  /// Breadth-first from the root: a link's parent always comes before it. links[0] is the root.
  std::vector<LinkDescription> links;
  /// joints[i] is ordered like its child link (joint order = order of links[1..]).
  std::vector<JointDescription> joints;

  /// Index of the named link or joint; throws std::out_of_range when there is none.
  int link_index(const std::string& name) const;
  int joint_index(const std::string& name) const;
  double total_mass_kg() const;
  /// Links of the subtree rooted at `link` (itself included), in breadth-first order.
  std::vector<int> subtree_links(int link) const;
};

/// Reads a URDF file. Throws std::runtime_error with the reason when the file cannot be parsed
/// or uses what this loader does not support (mesh geometry, floating/planar joints).
RobotDescription parse_urdf_file(const std::string& path);
/// Same as parse_urdf_file, from the XML text.
RobotDescription parse_urdf_string(const std::string& xml);

}  // namespace agdds::robot
