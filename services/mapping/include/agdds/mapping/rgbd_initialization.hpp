#pragma once
// The initial Gaussian map from RGB-D views (method.md section 1): every valid depth pixel is
// unprojected through its camera and pose into the world, the points are downsampled on a voxel
// grid (one Gaussian per occupied voxel at the centroid of its points, like PCL's VoxelGrid), and
// each Gaussian's parameters come from the averages of its points.

#include <vector>

#include "agdds/mapping/training_frame.hpp"
#include "agdds/splat/gaussian_map.hpp"

namespace agdds::mapping {

struct RgbdInitSettings {
  double voxel_size_m = 0.005;        ///< edge of the cubic voxels (grid anchored at the world origin), > 0
  double scale_per_spacing = 0.5;     ///< sigma = this x local spacing, > 0
  double opacity = 0.9;               ///< initial opacity, in (0, 1)
  double target_probability_clamp = 0.01;  ///< mask mean clamped to [c, 1 - c] before the logit, in (0, 0.5)
  int pixel_stride = 1;               ///< use every stride-th pixel in each direction, >= 1

  /// Empty string when usable, else the reason.
  std::string validate() const;
};

/// One Gaussian per occupied voxel, in order of the first point that fell into it (frames in
/// order, pixels row-major), so the result is deterministic. Per Gaussian:
///   mean = centroid of its points (world, metres);
///   log_scale = log(scale_per_spacing x spacing), spacing = max(voxel size, mean pixel footprint
///     depth / fx of its points) (the spacing of the downsampled points);
///   colour = SH DC of the mean rgb, (rgb - 0.5) / kShC0;
///   target logit = logit of the mean mask value, clamped; opacity logit = logit(opacity).
/// A pixel counts when its depth is valid (is_valid_depth) and within [near_m, far_m] of its camera.
/// Preconditions (throw std::invalid_argument): settings.validate() and every frame's validate()
/// are empty; throws std::out_of_range when a point's voxel coordinate exceeds the hash's range.
splat::GaussianMap initialize_from_rgbd(const std::vector<TrainingFrame>& frames, const RgbdInitSettings& settings);

}  // namespace agdds::mapping
