#pragma once
// How well a map reproduces the target's geometry, against the true mesh (docs/benchmarks.md,
// "Target fidelity"): the distance from each target Gaussian to the target's surface, and from
// points on the part of that surface the views saw to the nearest target Gaussian. Both in
// metres, as median and 90th percentile. Simulation only: it needs the true mesh.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "agdds/camera/pinhole_camera.hpp"
#include "agdds/frames/rgbd_frame.hpp"
#include "agdds/geometry/se3.hpp"
#include "agdds/robot/triangle_mesh.hpp"
#include "agdds/splat/gaussian_map.hpp"

namespace agdds::map_bench {

/// The Gaussians the grasp model treats as the target (docs/method.md: the point set).
struct TargetSelection {
  double min_target_probability = 0.5;
  double min_opacity = 0.2;
};

/// One view as the camera saw it (a noise-free render: its depth is the surface).
struct SeenView {
  camera::PinholeCamera camera;
  geometry::Pose world_T_camera;
  const frames::RgbdFrame* frame = nullptr;  ///< not owned; at `camera`'s resolution
};

struct DistanceStats {
  int count = 0;          ///< points measured; 0 leaves the rest 0
  double median_m = 0.0;
  double p90_m = 0.0;
};

struct TargetFidelity {
  int target_gaussians = 0;
  double target_sigma_median_m = 0.0;  ///< median size (isotropic sigma) of the target Gaussians
  int visible_surface_points = 0;
  DistanceStats map_to_surface;  ///< each target Gaussian's mean to the nearest point of the mesh
  DistanceStats surface_to_map;  ///< each seen surface point to the nearest target Gaussian mean
};

/// Distance from p to the closest point of triangle (a, b, c).
double point_triangle_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                               const Eigen::Vector3d& c);

/// Distance from p to the closest point of the mesh's surface. Precondition: >= 1 triangle.
double point_mesh_distance(const Eigen::Vector3d& p, const robot::TriangleMesh& mesh);

/// `count` points drawn uniformly over the mesh's area (seeded: the same points for the same
/// arguments), kept when at least one view saw them: the point's face is turned towards the camera
/// (outward winding) and the point projects into the view on a pixel of the target mask whose depth
/// is within `depth_tolerance_m` of the point's.
std::vector<Eigen::Vector3d> seen_surface_points(const robot::TriangleMesh& world_mesh, const std::vector<SeenView>& views,
                                                 int count, std::uint64_t seed, double depth_tolerance_m = 0.004);

/// Median and 90th percentile of the values (0 count for none). Reorders `values`.
DistanceStats distance_stats(std::vector<double>& values);

/// Both directions for `map`'s target Gaussians against the world-frame target mesh and the
/// surface points the views saw (seen_surface_points).
TargetFidelity target_fidelity(const splat::GaussianMap& map, const robot::TriangleMesh& world_mesh,
                               const std::vector<Eigen::Vector3d>& seen_points, const TargetSelection& selection = {});

/// Whether the camera images the whole mesh: every vertex in front of it (beyond near_m) and
/// inside the image (occlusion aside). The check that a view holds the target and its neighbours.
bool mesh_in_frame(const robot::TriangleMesh& world_mesh, const camera::PinholeCamera& camera,
                   const geometry::Pose& world_T_camera);

}  // namespace agdds::map_bench
