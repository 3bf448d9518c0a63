#pragma once
// Procedural graspable objects: ten shape families as closed triangle meshes, 2-7 cm across, with
// mass properties (uniform density) and friction. The object frame has z up when the object stands
// upright and its origin on the bottom face's centre (z = 0 is the resting plane).

#include <Eigen/Core>
#include <random>
#include <string>
#include <vector>

#include "agdds/robot/triangle_mesh.hpp"

namespace agdds::arm_sim {

enum class ObjectFamily { kBox, kCylinder, kSphere, kCapsule, kEllipsoid, kBottle, kMug, kBowl, kLBlock, kTBlock };
constexpr int kObjectFamilyCount = 10;

/// Lower-case name of a family ("box", "mug", ...).
const char* family_name(ObjectFamily family);

struct ObjectModel {
  ObjectFamily family = ObjectFamily::kBox;
  /// Closed parts in the object frame, coarsely tessellated; each becomes one contact surface.
  /// Parts may touch.
  std::vector<robot::TriangleMesh> parts;
  robot::TriangleMesh render_mesh;  ///< the same parts, finely tessellated, in one mesh
  double mass_kg = 0.0;
  Eigen::Vector3d com_m = Eigen::Vector3d::Zero();  ///< object frame
  Eigen::Matrix3d inertia_com_kgm2 = Eigen::Matrix3d::Zero();  ///< about the COM, object axes
  double friction = 0.7;            ///< Coulomb coefficient (static; dynamic is 0.8x)
  Eigen::Vector3d bounds_centre_m = Eigen::Vector3d::Zero();  ///< centre of the axis-aligned bounds
  double bounding_radius_m = 0.0;   ///< of the vertices about bounds_centre_m
  double footprint_radius_m = 0.0;  ///< largest horizontal extent about the origin when upright
};

/// One random object of `family`, sizes and density drawn from `rng`.
ObjectModel make_object(ObjectFamily family, std::mt19937& rng);

/// Mass properties of a union of closed meshes of uniform density scaled to `mass_kg`.
/// Precondition: positive total volume (outward winding).
void compute_mass_properties(const std::vector<robot::TriangleMesh>& parts, double mass_kg, Eigen::Vector3d* com_m,
                             Eigen::Matrix3d* inertia_com_kgm2);

}  // namespace agdds::arm_sim
