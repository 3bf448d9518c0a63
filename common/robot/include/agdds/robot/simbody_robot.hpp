#pragma once
// Builds a RobotDescription (or one of its subtrees) into a Simbody multibody system. This header
// includes Simbody; kinematics-only users should include robot_model.hpp instead.

#ifdef NDEBUG
// Debian's Simbody is built without NDEBUG and its class layouts depend on it: compile this source
// with ${AGDDS_SIMBODY_COMPILE_OPTIONS} (-UNDEBUG), see common/robot/CMakeLists.txt.
#error "sources including Simbody must be compiled without NDEBUG"
#endif
#include <Simbody.h>

#include <string>
#include <vector>

#include "agdds/robot/robot_description.hpp"

namespace agdds::robot {

struct SimbodyRobotOptions {
  /// Link whose subtree is built; empty = the description's root (the whole robot).
  std::string root_link;
  /// How the root link is attached to Ground: welded at ground_T_root, or on a Translation
  /// mobilizer whose fixed frame is ground_T_root (3 q: translation in that frame), which is how
  /// a floating gripper is driven along straight lines at a fixed orientation.
  enum class Base { kWeld, kTranslation };
  Base base = Base::kWeld;
  SimTK::Transform ground_T_root;
  /// Joint limits as stiff stops (Force::MobilityLinearStop) and URDF damping as dampers.
  bool add_joint_limits = true;
  bool add_joint_damping = true;
  double limit_stiffness = 1e4;   ///< N m/rad or N/m
  double limit_dissipation = 1.0;  ///< 1/(rad/s)
  /// Collision shapes as contact surfaces (triangle meshes; spheres stay spheres). All of the
  /// robot's surfaces join one clique, so the robot does not collide with itself.
  bool add_contact = false;
  SimTK::ContactMaterial contact_material{1e6, 1.0, 1.0, 0.8, 0.0};
  double contact_thickness_m = 0.05;  ///< elastic-foundation layer thickness
  /// Boxes become meshes with this many quads per face edge; 0 = make_shape_mesh's ~1.5 cm quads.
  int contact_box_divisions = 0;
  /// Only links in this list get contact surfaces; empty = all built links.
  std::vector<std::string> contact_links;
};

/// What was built: for each link of the description, its mobilized body (invalid when the link is
/// outside the built subtree); for each joint, the mobilized body it moves.
struct SimbodyRobot {
  std::vector<SimTK::MobilizedBodyIndex> link_body;  ///< indexed like RobotDescription::links
  std::vector<SimTK::MobilizedBodyIndex> joint_body;  ///< indexed like RobotDescription::joints
  SimTK::ContactCliqueId clique;
};

/// Adds bodies, mobilizers (Pin/Slider turned onto the URDF axis, Weld for fixed joints) and the
/// requested forces. Must be called before the system's topology is realized. Throws
/// std::invalid_argument when the root link is unknown.
SimbodyRobot add_robot_to_system(const RobotDescription& robot, SimTK::SimbodyMatterSubsystem& matter,
                                 SimTK::GeneralForceSubsystem& forces, const SimbodyRobotOptions& options);

/// Simbody transform of an Eigen pose, and back.
SimTK::Transform to_simtk(const Pose& T);
Pose from_simtk(const SimTK::Transform& T);

/// Simbody contact mesh of a triangle mesh (copies vertices and faces).
SimTK::PolygonalMesh to_polygonal_mesh(const struct TriangleMesh& mesh);

}  // namespace agdds::robot
