#include "agdds/mapping/rgbd_initialization.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "agdds/mapping/voxel_hash.hpp"

namespace agdds::mapping {
namespace {

struct VoxelSums {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d rgb = Eigen::Vector3d::Zero();
  double mask = 0.0;
  double footprint_m = 0.0;
  int count = 0;
};

double logit(double p) { return std::log(p / (1.0 - p)); }

}  // namespace

std::string RgbdInitSettings::validate() const {
  if (!(std::isfinite(voxel_size_m) && voxel_size_m > 0.0)) return "voxel_size_m must be finite and > 0";
  if (!(std::isfinite(scale_per_spacing) && scale_per_spacing > 0.0)) return "scale_per_spacing must be finite and > 0";
  if (!(opacity > 0.0 && opacity < 1.0)) return "opacity must be in (0, 1)";
  if (!(target_probability_clamp > 0.0 && target_probability_clamp < 0.5))
    return "target_probability_clamp must be in (0, 0.5)";
  if (pixel_stride < 1) return "pixel_stride must be >= 1";
  return {};
}

splat::GaussianMap initialize_from_rgbd(const std::vector<TrainingFrame>& frames, const RgbdInitSettings& settings) {
  const std::string why = settings.validate();
  if (!why.empty()) throw std::invalid_argument("initialize_from_rgbd: " + why);
  for (std::size_t f = 0; f < frames.size(); ++f) {
    const std::string fw = frames[f].validate();
    if (!fw.empty()) throw std::invalid_argument("initialize_from_rgbd: frame " + std::to_string(f) + ": " + fw);
  }
  VoxelHash hash;
  std::vector<VoxelSums> sums;
  const double inv_voxel = 1.0 / settings.voxel_size_m;
  for (const TrainingFrame& frame : frames) {
    const camera::PinholeCamera& cam = frame.camera;
    for (int r = 0; r < cam.height; r += settings.pixel_stride) {
      for (int c = 0; c < cam.width; c += settings.pixel_stride) {
        const std::size_t i = static_cast<std::size_t>(r) * cam.width + c;
        const float z = frame.depth_m[i];
        if (!is_valid_depth(z) || z < cam.near_m || z > cam.far_m) continue;
        const Eigen::Vector3d p = frame.world_T_camera * cam.unproject_pixel(c, r, z);
        const auto vx = static_cast<std::int64_t>(std::floor(p.x() * inv_voxel));
        const auto vy = static_cast<std::int64_t>(std::floor(p.y() * inv_voxel));
        const auto vz = static_cast<std::int64_t>(std::floor(p.z() * inv_voxel));
        const int k = hash.find_or_insert(vx, vy, vz);
        if (k == static_cast<int>(sums.size())) sums.emplace_back();
        VoxelSums& s = sums[static_cast<std::size_t>(k)];
        s.position += p;
        s.rgb += Eigen::Vector3d(frame.rgb[3 * i], frame.rgb[3 * i + 1], frame.rgb[3 * i + 2]);
        s.mask += frame.target_mask[i];
        s.footprint_m += z / cam.fx;
        ++s.count;
      }
    }
  }
  splat::GaussianMap map;
  map.resize(static_cast<int>(sums.size()));
  const double c = settings.target_probability_clamp;
  const float opacity_logit = static_cast<float>(logit(settings.opacity));
  for (std::size_t k = 0; k < sums.size(); ++k) {
    const VoxelSums& s = sums[k];
    const double inv = 1.0 / s.count;
    const Eigen::Index row = static_cast<Eigen::Index>(k);
    map.means.row(row) = (s.position * inv).cast<float>().transpose();
    const double spacing = std::max(settings.voxel_size_m, s.footprint_m * inv);
    map.log_scales[row] = static_cast<float>(std::log(settings.scale_per_spacing * spacing));
    map.opacity_logits[row] = opacity_logit;
    map.colors.row(row) = ((s.rgb * inv - Eigen::Vector3d::Constant(0.5)) / splat::kShC0).cast<float>().transpose();
    map.target_logits[row] = static_cast<float>(logit(std::min(std::max(s.mask * inv, c), 1.0 - c)));
  }
  return map;
}

}  // namespace agdds::mapping
