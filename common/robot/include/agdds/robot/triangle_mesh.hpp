#pragma once
// Closed triangle meshes of primitive and lathed shapes. One mesh source for both contact
// (Simbody elastic-foundation meshes) and rendering, so that what is seen is what collides.
// Triangles are counter-clockwise seen from outside (outward normals).

#include <Eigen/Core>
#include <utility>
#include <vector>

#include "agdds/robot/robot_description.hpp"

namespace agdds::robot {

struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> triangles;

  /// Appends `other` transformed by `T` (vertices are not merged; parts stay separately closed).
  void append(const TriangleMesh& other, const Pose& T = Pose::Identity());
  /// Merges vertices closer than `tolerance_m` (grid-quantised), so that faces built separately
  /// share edges; Simbody's contact meshes require every edge to be shared by two faces.
  void merge_duplicate_vertices(double tolerance_m = 1e-9);
  /// Volume by the divergence theorem; positive for a closed mesh with outward winding.
  double signed_volume_m3() const;
  /// Axis-aligned bounds (min, max) of the vertices. Precondition: at least one vertex.
  std::pair<Eigen::Vector3d, Eigen::Vector3d> bounds() const;
};

/// Box centred at the origin with the given full extents, each face split into
/// `divisions` x `divisions` quads (similar triangle sizes keep elastic-foundation contact even).
TriangleMesh make_box_mesh(const Eigen::Vector3d& size_m, int divisions = 1);

/// Surface of revolution about z of a profile of (radius, z) points, going from a point on the
/// axis (radius 0) to another point on the axis. Preconditions: >= 3 points, first and last
/// radius 0, inner radii > 0, `segments` >= 3. The profile runs bottom to top on the outside for
/// outward winding (counter-clockwise in the (r, z) half-plane seen with r to the right).
TriangleMesh make_lathe_mesh(const std::vector<Eigen::Vector2d>& profile_rz, int segments);

/// Cylinder about z, centred at the origin.
TriangleMesh make_cylinder_mesh(double radius_m, double length_m, int segments = 24);
/// Sphere centred at the origin (a lathed semicircle with `rings` latitude bands).
TriangleMesh make_sphere_mesh(double radius_m, int segments = 20, int rings = 10);
/// Ellipsoid with semi-axes (a, b, c) along x, y, z.
TriangleMesh make_ellipsoid_mesh(const Eigen::Vector3d& semi_axes_m, int segments = 20, int rings = 10);
/// Capsule about z: cylinder of `length_m` (between the hemisphere centres) with round caps.
TriangleMesh make_capsule_mesh(double radius_m, double length_m, int segments = 20, int rings = 8);

/// Mesh of a URDF primitive shape, in the shape's own frame.
TriangleMesh make_shape_mesh(const Shape& shape);

}  // namespace agdds::robot
