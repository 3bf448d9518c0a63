#pragma once
// Pinhole camera with the OpenCV optical frame: x right, y down, z forward (viewing direction).
// Pixel (u, v) has its centre at (u + 0.5, v + 0.5) in continuous image coordinates, so a point on
// the optical axis projects to (cx, cy) and cx = width / 2 is the image centre.

#include <Eigen/Core>
#include <cmath>
#include <string>

namespace agdds::camera {

struct PinholeCamera {
  int width = 0;
  int height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
  double near_m = 0.02;  ///< closer points are not imaged
  double far_m = 5.0;    ///< farther points give no depth return

  /// A camera with square pixels and the given horizontal field of view.
  static PinholeCamera from_horizontal_fov(int width, int height, double hfov_rad);
  /// The horizontal field of view (radians) that from_horizontal_fov was given.
  double horizontal_fov() const { return 2.0 * std::atan(0.5 * width / fx); }

  /// Empty string when the intrinsics are usable, otherwise the reason they are not.
  std::string validate() const;

  /// Continuous image coordinates of a camera-frame point (z must be > 0).
  Eigen::Vector2d project(const Eigen::Vector3d& p_cam) const {
    return {fx * p_cam.x() / p_cam.z() + cx, fy * p_cam.y() / p_cam.z() + cy};
  }
  /// Camera-frame point at depth z (metres along the optical axis) through continuous (u, v).
  Eigen::Vector3d unproject(double u, double v, double z) const {
    return {(u - cx) / fx * z, (v - cy) / fy * z, z};
  }
  /// Camera-frame point seen at the centre of pixel (col, row) with depth z.
  Eigen::Vector3d unproject_pixel(int col, int row, double z) const { return unproject(col + 0.5, row + 0.5, z); }
  /// Unit ray direction (camera frame) through the centre of pixel (col, row).
  Eigen::Vector3d pixel_ray(int col, int row) const { return unproject_pixel(col, row, 1.0).normalized(); }

  int pixel_count() const { return width * height; }
};

}  // namespace agdds::camera
