#include "agdds/view_selection/tsdf_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace agdds::view_selection {

std::string AxisBox::validate() const {
  if (!min_m.allFinite() || !max_m.allFinite()) return "box corners must be finite";
  if ((min_m.array() > max_m.array()).any()) return "box min must be <= max on every axis";
  return {};
}

std::string DepthView::validate() const {
  if (const std::string e = camera.validate(); !e.empty()) return "camera: " + e;
  if (!world_T_camera.matrix().allFinite()) return "world_T_camera must be finite";
  if (depth_m.size() != static_cast<std::size_t>(camera.pixel_count()))
    return "depth has " + std::to_string(depth_m.size()) + " entries, the camera " +
           std::to_string(camera.pixel_count()) + " pixels";
  return {};
}

std::string TsdfSettings::validate() const {
  if (!(voxel_size_m > 0.0) || !std::isfinite(voxel_size_m)) return "tsdf.voxel_size_m must be > 0";
  if (!(truncation_m > 0.0) || !std::isfinite(truncation_m)) return "tsdf.truncation_m must be > 0";
  if (!(margin_m >= 0.0) || !std::isfinite(margin_m)) return "tsdf.margin_m must be >= 0";
  if (ray_pixel_stride < 1) return "tsdf.ray_pixel_stride must be >= 1";
  if (max_voxels < 1) return "tsdf.max_voxels must be >= 1";
  return {};
}

TsdfGrid::TsdfGrid(const AxisBox& box, const TsdfSettings& settings) : settings_(settings) {
  if (const std::string e = settings.validate(); !e.empty()) throw std::invalid_argument("TsdfGrid: " + e);
  if (const std::string e = box.validate(); !e.empty()) throw std::invalid_argument("TsdfGrid: " + e);
  const Eigen::Vector3d lo = box.min_m.array() - settings.margin_m;
  const Eigen::Vector3d extent = (box.max_m - box.min_m).array() + 2.0 * settings.margin_m;
  double voxels = 1.0;
  for (int a = 0; a < 3; ++a) {
    dims_[a] = std::max(1, static_cast<int>(std::ceil(extent[a] / settings.voxel_size_m - 1e-9)));
    voxels *= dims_[a];
  }
  if (voxels > settings.max_voxels)
    throw std::invalid_argument("TsdfGrid: " + std::to_string(static_cast<long long>(voxels)) +
                                " voxels exceed tsdf.max_voxels " + std::to_string(settings.max_voxels));
  bounds_.min_m = lo;
  bounds_.max_m = lo + dims_.cast<double>() * settings.voxel_size_m;
  tsdf_.assign(static_cast<std::size_t>(voxels), 1.0f);
  weight_.assign(static_cast<std::size_t>(voxels), 0.0f);
}

int TsdfGrid::voxel_index(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d q = (p - bounds_.min_m) / settings_.voxel_size_m;
  const int i = static_cast<int>(std::floor(q.x())), j = static_cast<int>(std::floor(q.y())),
            k = static_cast<int>(std::floor(q.z()));
  if (i < 0 || j < 0 || k < 0 || i >= dims_.x() || j >= dims_.y() || k >= dims_.z()) return -1;
  return (k * dims_.y() + j) * dims_.x() + i;
}

Eigen::Vector3d TsdfGrid::voxel_centre(int index) const {
  const int i = index % dims_.x(), j = (index / dims_.x()) % dims_.y(), k = index / (dims_.x() * dims_.y());
  return bounds_.min_m + (Eigen::Vector3d(i, j, k).array() + 0.5).matrix() * settings_.voxel_size_m;
}

int TsdfGrid::observed_count() const {
  return static_cast<int>(std::count_if(weight_.begin(), weight_.end(), [](float w) { return w > 0.0f; }));
}

void TsdfGrid::integrate(const DepthView& view) {
  if (const std::string e = view.validate(); !e.empty()) throw std::invalid_argument("TsdfGrid::integrate: " + e);
  const geometry::Pose camera_T_world = view.world_T_camera.inverse();
  const Eigen::Matrix3d R = camera_T_world.linear();
  const Eigen::Vector3d t = camera_T_world.translation();
  const camera::PinholeCamera& cam = view.camera;
  const double trunc = settings_.truncation_m;
  for (int index = 0; index < voxel_count(); ++index) {
    const Eigen::Vector3d p = R * voxel_centre(index) + t;
    if (p.z() <= cam.near_m) continue;
    const Eigen::Vector2d uv = cam.project(p);
    const int col = static_cast<int>(std::floor(uv.x())), row = static_cast<int>(std::floor(uv.y()));
    if (col < 0 || row < 0 || col >= cam.width || row >= cam.height) continue;
    const float d = view.depth_m[static_cast<std::size_t>(row) * cam.width + col];
    if (!(d > 0.0f) || !std::isfinite(d) || d > cam.far_m) continue;
    const double sdf = static_cast<double>(d) - p.z();  // along the optical axis, as depth is z
    if (sdf < -trunc) continue;                          // hidden behind the surface: no information
    const float value = static_cast<float>(std::min(1.0, sdf / trunc));
    float& w = weight_[index];
    tsdf_[index] = (tsdf_[index] * w + value) / (w + 1.0f);
    w += 1.0f;
  }
}

int TsdfGrid::count_unobserved_hits(const camera::PinholeCamera& camera, const geometry::Pose& world_T_camera,
                                    const AxisBox& count_box, std::vector<std::uint32_t>& visit_stamp) const {
  if (const std::string e = camera.validate(); !e.empty())
    throw std::invalid_argument("TsdfGrid::count_unobserved_hits: camera: " + e);
  // visit_stamp[voxel] == stamp marks a voxel counted in this call; the last slot keeps the stamp.
  const std::size_t n = weight_.size();
  if (visit_stamp.size() != n + 1) visit_stamp.assign(n + 1, 0);
  std::uint32_t stamp = visit_stamp[n] + 1;
  if (stamp == 0) {  // wrapped: forget every old mark
    std::fill(visit_stamp.begin(), visit_stamp.end(), 0);
    stamp = 1;
  }
  visit_stamp[n] = stamp;

  const Eigen::Vector3d origin = world_T_camera.translation();
  const Eigen::Matrix3d R = world_T_camera.linear();
  const double step = 0.5 * settings_.voxel_size_m;
  const int stride = settings_.ray_pixel_stride;
  int count = 0;
  for (int row = stride / 2; row < camera.height; row += stride) {
    for (int col = stride / 2; col < camera.width; col += stride) {
      const Eigen::Vector3d dir = R * camera.pixel_ray(col, row);
      // Slab intersection of the ray with the grid.
      double t_enter = 0.0, t_exit = std::numeric_limits<double>::infinity();
      for (int a = 0; a < 3; ++a) {
        if (std::abs(dir[a]) < 1e-12) {
          if (origin[a] < bounds_.min_m[a] || origin[a] > bounds_.max_m[a]) t_exit = -1.0;
          continue;
        }
        double t0 = (bounds_.min_m[a] - origin[a]) / dir[a], t1 = (bounds_.max_m[a] - origin[a]) / dir[a];
        if (t0 > t1) std::swap(t0, t1);
        t_enter = std::max(t_enter, t0);
        t_exit = std::min(t_exit, t1);
      }
      if (!(t_exit > t_enter)) continue;
      for (double s = t_enter + 0.5 * step; s < t_exit; s += step) {
        const Eigen::Vector3d p = origin + s * dir;
        const int index = voxel_index(p);
        if (index < 0) continue;
        if (weight_[index] > 0.0f) {
          if (tsdf_[index] <= 0.0f) break;  // an observed surface (or behind one) stops the ray
          continue;
        }
        if (visit_stamp[index] == stamp) continue;
        if (!count_box.contains(voxel_centre(index))) continue;
        visit_stamp[index] = stamp;
        ++count;
      }
    }
  }
  return count;
}

}  // namespace agdds::view_selection
