#include "agdds/inference/map_point_set.hpp"

#include <pcl/filters/farthest_point_sampling.h>
#include <pcl/filters/uniform_sampling.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace agdds::inference {

std::string MapPointSettings::validate() const {
  if (!(min_opacity >= 0 && min_opacity < 1)) return "min_opacity must be in [0, 1)";
  if (!(target_threshold > 0 && target_threshold < 1)) return "target_threshold must be in (0, 1)";
  if (max_points < 1) return "max_points must be >= 1";
  if (!(voxel_m >= 0)) return "voxel_m must be >= 0";
  if (!(cluster_tolerance_m > 0)) return "cluster_tolerance_m must be > 0";
  if (!(background_radius_m > 0)) return "background_radius_m must be > 0";
  if (min_target_points < 1) return "min_target_points must be >= 1";
  return "";
}

namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;

Cloud::Ptr cloud_of(const splat::GaussianMap& map, const std::vector<int>& idx) {
  Cloud::Ptr c(new Cloud);
  c->reserve(idx.size());
  for (int i : idx) c->push_back(pcl::PointXYZ(map.means(i, 0), map.means(i, 1), map.means(i, 2)));
  return c;
}

// The Gaussians of `idx` that uniform sampling keeps (one per voxel, nearest its centre).
std::vector<int> voxel_sample(const splat::GaussianMap& map, const std::vector<int>& idx, double voxel_m) {
  if (voxel_m <= 0 || idx.size() < 2) return idx;
  pcl::UniformSampling<pcl::PointXYZ> us(true);
  us.setInputCloud(cloud_of(map, idx));
  us.setRadiusSearch(voxel_m);
  Cloud kept;
  us.filter(kept);
  std::vector<bool> removed(idx.size(), false);
  for (int r : *us.getRemovedIndices()) removed[r] = true;
  std::vector<int> out;
  for (std::size_t k = 0; k < idx.size(); ++k)
    if (!removed[k]) out.push_back(idx[k]);
  return out;
}

// At most n of idx by farthest-point sampling (deterministic seed), sorted by Gaussian index.
std::vector<int> farthest_points(const splat::GaussianMap& map, std::vector<int> idx, int n) {
  if (static_cast<int>(idx.size()) > n) {
    pcl::FarthestPointSampling<pcl::PointXYZ> fps;
    fps.setInputCloud(cloud_of(map, idx));
    fps.setSample(static_cast<std::size_t>(n));
    fps.setSeed(1);
    pcl::Indices picked;
    fps.filter(picked);
    std::vector<int> out;
    for (int k : picked) out.push_back(idx[k]);
    idx = std::move(out);
  }
  std::sort(idx.begin(), idx.end());
  return idx;
}

float sigmoid(float x) { return 1.0f / (1.0f + std::exp(-x)); }

}  // namespace

Expected<MapPointSet> extract_map_points(const splat::GaussianMap& map, const MapPointSettings& s) {
  if (const std::string why = s.validate(); !why.empty()) throw std::invalid_argument("MapPointSettings: " + why);
  if (const std::string why = map.validate(); !why.empty()) {
    return Failure::invalid_argument("the map is not usable: " + why);
  }
  std::vector<int> target, other;
  for (int i = 0; i < map.size(); ++i) {
    if (sigmoid(map.opacity_logits(i)) <= s.min_opacity) continue;
    (sigmoid(map.target_logits(i)) > s.target_threshold ? target : other).push_back(i);
  }
  if (target.empty()) {
    return Failure::invalid_argument("the map has no target Gaussians (none with opacity > " + std::to_string(s.min_opacity) +
                                     " and target probability > " + std::to_string(s.target_threshold) + ")");
  }
  target = voxel_sample(map, target, s.voxel_m);

  // Floaters: keep the largest cluster and those at least half its size.
  MapPointSet set;
  {
    Cloud::Ptr cloud = cloud_of(map, target);
    pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>);
    tree->setInputCloud(cloud);
    pcl::EuclideanClusterExtraction<pcl::PointXYZ> ec;
    ec.setClusterTolerance(s.cluster_tolerance_m);
    ec.setMinClusterSize(1);
    ec.setMaxClusterSize(static_cast<int>(cloud->size()));
    ec.setSearchMethod(tree);
    ec.setInputCloud(cloud);
    std::vector<pcl::PointIndices> clusters;
    ec.extract(clusters);
    std::size_t largest = 0;
    for (const auto& c : clusters) largest = std::max(largest, c.indices.size());
    std::vector<int> kept;
    for (const auto& c : clusters)
      if (2 * c.indices.size() >= largest)
        for (int k : c.indices) kept.push_back(target[k]);
    set.dropped_floaters = static_cast<int>(target.size() - kept.size());
    target = std::move(kept);
  }
  if (static_cast<int>(target.size()) < s.min_target_points) {
    return Failure::invalid_argument("the map shows too little of the target: " + std::to_string(target.size()) +
                                     " points after removing floaters (at least " + std::to_string(s.min_target_points) +
                                     " needed)");
  }
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (int i : target) centre += map.means.row(i).transpose().cast<double>();
  centre /= static_cast<double>(target.size());

  std::vector<int> near;
  for (int i : other)
    if ((map.means.row(i).transpose().cast<double>() - centre).norm() <= s.background_radius_m) near.push_back(i);
  near = voxel_sample(map, near, s.voxel_m);

  set.target_index = farthest_points(map, target, s.max_points);
  set.background_index = farthest_points(map, near, s.max_points);
  set.points.centre_world = centre;
  auto fill = [&](const std::vector<int>& idx, Eigen::Matrix3Xd* m) {
    m->resize(3, static_cast<int>(idx.size()));
    for (std::size_t k = 0; k < idx.size(); ++k) m->col(static_cast<int>(k)) = map.means.row(idx[k]).transpose().cast<double>() - centre;
  };
  fill(set.target_index, &set.points.target);
  fill(set.background_index, &set.points.background);
  return set;
}

}  // namespace agdds::inference
