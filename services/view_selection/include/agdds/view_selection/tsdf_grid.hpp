#pragma once
// A small truncated signed distance grid over an axis-aligned box, fused from the depth images of
// the views taken so far, and the "Breyer" next-best-view gain of a candidate camera: the number
// of distinct unobserved voxels inside the target's box that the candidate's rays reach before
// they hit an observed surface. See docs/view_selection.md.
//
// Our own grid, not OpenCV's: cv::kinfu / cv::rgbd TSDF volumes live in opencv_contrib (Debian's
// libopencv-contrib-dev), not in the core modules of libopencv-dev.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "agdds/camera/pinhole_camera.hpp"
#include "agdds/geometry/se3.hpp"

namespace agdds::view_selection {

/// An axis-aligned box in the world frame, metres. Valid when finite and min_m <= max_m per axis.
struct AxisBox {
  Eigen::Vector3d min_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d max_m = Eigen::Vector3d::Zero();

  bool contains(const Eigen::Vector3d& p) const {
    return (p.array() >= min_m.array()).all() && (p.array() <= max_m.array()).all();
  }
  /// Empty string when finite and min_m <= max_m per axis, else the reason.
  std::string validate() const;
};

/// One captured depth image: camera-frame z in metres per pixel, row-major, camera.width x
/// camera.height; 0 (or non-finite, or beyond camera.far_m) means no depth return.
struct DepthView {
  camera::PinholeCamera camera;
  geometry::Pose world_T_camera = geometry::Pose::Identity();
  std::vector<float> depth_m;

  /// Empty string when the camera is valid and depth_m has width x height entries, else the reason.
  std::string validate() const;
};

struct TsdfSettings {
  double voxel_size_m = 0.005;   ///< edge of a cubic voxel, > 0
  double truncation_m = 0.02;    ///< signed distances are clamped to +-truncation_m, > 0
  double margin_m = 0.10;        ///< the grid is the target box grown by this on every side, >= 0
  int ray_pixel_stride = 2;      ///< the candidate casts one ray per stride x stride pixels, >= 1
  int max_voxels = 8'000'000;    ///< refuse grids larger than this (memory guard), >= 1

  /// Empty string when usable, else the reason.
  std::string validate() const;
};

/// Voxel grid with a running weighted mean of the truncated signed distance (+1 in front of a
/// surface, 0 at it, -1 at truncation_m behind it) and the number of depth samples per voxel.
/// A voxel with weight 0 is unobserved. Allocates its voxels once, in the constructor.
class TsdfGrid {
 public:
  /// The grid covers `box` grown by settings.margin_m, in cubes of settings.voxel_size_m.
  /// Preconditions (throw std::invalid_argument): settings.validate() and box.validate() are
  /// empty, and the grid has at most settings.max_voxels voxels.
  TsdfGrid(const AxisBox& box, const TsdfSettings& settings);

  /// Fuses one depth image (nearest pixel per voxel centre). Voxels more than truncation_m behind
  /// the measured surface, outside the image or at pixels without a return are left unchanged.
  /// Precondition (throws std::invalid_argument): view.validate() is empty.
  void integrate(const DepthView& view);

  /// Distinct unobserved voxels whose centre lies in `count_box` that rays of `camera` placed at
  /// world_T_camera (one per ray_pixel_stride^2 pixels, through the pixel centre at the block's
  /// middle) traverse before reaching an observed voxel with signed distance <= 0 (a surface or
  /// behind one). `visit_stamp` is the caller's scratch (resized to voxel_count(), keep one per
  /// thread and reuse it: no allocation after the first call); the result does not depend on its
  /// content. Precondition (throws std::invalid_argument): camera.validate() is empty.
  int count_unobserved_hits(const camera::PinholeCamera& camera, const geometry::Pose& world_T_camera,
                            const AxisBox& count_box, std::vector<std::uint32_t>& visit_stamp) const;

  int voxel_count() const { return static_cast<int>(weight_.size()); }
  Eigen::Vector3i dimensions() const { return dims_; }
  const AxisBox& bounds() const { return bounds_; }
  /// Voxels with at least one depth sample.
  int observed_count() const;
  /// Index of the voxel containing p, or -1 outside the grid.
  int voxel_index(const Eigen::Vector3d& p) const;
  Eigen::Vector3d voxel_centre(int index) const;
  float signed_distance(int index) const { return tsdf_[index]; }  ///< in [-1, 1], truncation units
  float weight(int index) const { return weight_[index]; }

 private:
  TsdfSettings settings_;
  AxisBox bounds_;
  Eigen::Vector3i dims_ = Eigen::Vector3i::Zero();
  std::vector<float> tsdf_;
  std::vector<float> weight_;
};

}  // namespace agdds::view_selection
