#pragma once
// What the grasp model sees of a GaussianMap (docs/method.md, grasp model input): a deterministic
// point set of Gaussian means. Steps, with PCL for the point-cloud work:
//  1. Gaussians with finite parameters and opacity > min_opacity; split by target probability
//     (> target_threshold: target).
//  2. Target: uniform sampling on a voxel grid (pcl::UniformSampling keeps the point nearest each
//     voxel's centre: a real Gaussian, so gradients reach its mean), then Euclidean clustering
//     (k-d tree) keeping the largest cluster and every cluster at least half its size: drops
//     floaters. The centre is the mean of the kept target points.
//  3. Background: non-target Gaussians within background_radius_m of the centre, voxel-sampled.
//  4. Each set reduced to at most max_points by farthest-point sampling (pcl::FarthestPointSampling,
//     fixed seed), then sorted by Gaussian index (the order does not depend on PCL internals).
// Every selected point is the mean of one Gaussian (target_index / background_index), so a gradient
// with respect to the points is a gradient with respect to those means.

#include <string>
#include <vector>

#include "agdds/expected/expected.hpp"
#include "agdds/inference/scene_points.hpp"
#include "agdds/splat/gaussian_map.hpp"

namespace agdds::inference {

struct MapPointSettings {
  double min_opacity = 0.2;          ///< reference setting
  double target_threshold = 0.5;     ///< target probability above which a Gaussian is the target's
  int max_points = 512;              ///< per set (target, background); reference setting 512
  double voxel_m = 0.002;            ///< uniform-sampling voxel; 0 = keep every Gaussian
  double cluster_tolerance_m = 0.015; ///< target points closer than this are one cluster
  double background_radius_m = 0.12; ///< background Gaussians kept within this of the centre
  int min_target_points = 16;        ///< fewer after clustering: the map does not show the target

  /// "" when usable, else why not.
  std::string validate() const;
};

struct MapPointSet {
  ScenePoints points;
  std::vector<int> target_index;      ///< Gaussian of each target column
  std::vector<int> background_index;  ///< Gaussian of each background column
  int dropped_floaters = 0;           ///< target points outside the kept clusters
};

/// The point set, or why there is none (STATUS_INVALID_ARGUMENT): a map with mismatched sizes or
/// non-finite entries, no Gaussian above min_opacity with target probability above the threshold,
/// fewer than min_target_points target points after clustering. Precondition
/// (std::invalid_argument): settings.validate() is empty.
Expected<MapPointSet> extract_map_points(const splat::GaussianMap& map, const MapPointSettings& settings = {});

}  // namespace agdds::inference
