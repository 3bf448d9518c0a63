#pragma once
// Small synthetic scenes for the view selection tests: a map of two clusters of Gaussians, and
// exact depth images of a box standing on a table (analytic ray casting).

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "agdds/camera/pinhole_camera.hpp"
#include "agdds/geometry/se3.hpp"
#include "agdds/splat/gaussian_map.hpp"
#include "agdds/view_selection/tsdf_grid.hpp"

namespace agdds::view_selection::testing {

/// Cluster a (indices [0, per_cluster)) around centre_a and cluster b after it around centre_b:
/// small opaque Gaussians uniform in a cube of side 4 cm.
inline splat::GaussianMap two_cluster_map(const Eigen::Vector3d& centre_a, const Eigen::Vector3d& centre_b,
                                          int per_cluster, unsigned seed = 3) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> offset(-0.02, 0.02);
  splat::GaussianMap map;
  map.resize(2 * per_cluster);
  for (int i = 0; i < 2 * per_cluster; ++i) {
    const Eigen::Vector3d c = i < per_cluster ? centre_a : centre_b;
    const Eigen::Vector3d p = c + Eigen::Vector3d(offset(rng), offset(rng), offset(rng));
    map.means.row(i) = p.cast<float>().transpose();
    map.log_scales[i] = std::log(0.006f);
    map.opacity_logits[i] = 2.0f;
    map.colors.row(i).setZero();
    map.target_logits[i] = 0.0f;
  }
  return map;
}

/// A box on the table plane z = 0 (the box's bottom face rests on it).
struct BoxOnTable {
  AxisBox box;

  /// Camera-frame z of the first surface along the ray through pixel (col, row); 0 when none
  /// within far_m.
  float depth_at(const camera::PinholeCamera& cam, const geometry::Pose& world_T_camera, int col, int row) const {
    const Eigen::Vector3d ray_cam = cam.pixel_ray(col, row);
    const Eigen::Vector3d o = world_T_camera.translation(), d = world_T_camera.linear() * ray_cam;
    double t_best = std::numeric_limits<double>::infinity();
    if (d.z() < -1e-12) t_best = -o.z() / d.z();
    double t0 = 0.0, t1 = std::numeric_limits<double>::infinity();
    bool hit = true;
    for (int a = 0; a < 3 && hit; ++a) {
      if (std::abs(d[a]) < 1e-12) {
        hit = o[a] >= box.min_m[a] && o[a] <= box.max_m[a];
        continue;
      }
      double ta = (box.min_m[a] - o[a]) / d[a], tb = (box.max_m[a] - o[a]) / d[a];
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
    }
    if (hit && t1 >= t0 && t0 > 0.0) t_best = std::min(t_best, t0);
    const double z = t_best * ray_cam.z();
    return std::isfinite(z) && z <= cam.far_m ? static_cast<float>(z) : 0.0f;
  }

  DepthView view(const camera::PinholeCamera& cam, const geometry::Pose& world_T_camera) const {
    DepthView v;
    v.camera = cam;
    v.world_T_camera = world_T_camera;
    v.depth_m.resize(cam.pixel_count());
    for (int r = 0; r < cam.height; ++r)
      for (int c = 0; c < cam.width; ++c) v.depth_m[r * cam.width + c] = depth_at(cam, world_T_camera, c, r);
    return v;
  }
};

}  // namespace agdds::view_selection::testing
