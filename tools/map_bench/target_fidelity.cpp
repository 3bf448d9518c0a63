#include "target_fidelity.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

namespace agdds::map_bench {

namespace {
double sigmoid(double x) { return 1.0 / (1.0 + std::exp(-x)); }
}  // namespace

double point_triangle_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                               const Eigen::Vector3d& c) {
  // The closest point by the Voronoi region of p: a vertex, an edge or the face (barycentric).
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return ap.norm();
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return bp.norm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return (p - (a + d1 / (d1 - d3) * ab)).norm();
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return cp.norm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return (p - (a + d2 / (d2 - d6) * ac)).norm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return (p - (b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b))).norm();
  const double denom = va + vb + vc;
  if (!(denom > 0)) return std::min({ap.norm(), bp.norm(), cp.norm()});  // degenerate triangle
  const double v = vb / denom, w = vc / denom;
  return (p - (a + v * ab + w * ac)).norm();
}

double point_mesh_distance(const Eigen::Vector3d& p, const robot::TriangleMesh& mesh) {
  if (mesh.triangles.empty()) throw std::invalid_argument("point_mesh_distance: the mesh has no triangle");
  double best = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3d &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
    // No triangle whose nearest vertex is farther than its longest edge beyond `best` can win.
    const double reach = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
    if ((p - a).norm() - reach > best) continue;
    best = std::min(best, point_triangle_distance(p, a, b, c));
  }
  return best;
}

std::vector<Eigen::Vector3d> seen_surface_points(const robot::TriangleMesh& world_mesh, const std::vector<SeenView>& views,
                                                 int count, std::uint64_t seed, double depth_tolerance_m) {
  if (world_mesh.triangles.empty() || count <= 0) return {};
  std::vector<double> cumulative_area;
  cumulative_area.reserve(world_mesh.triangles.size());
  double total = 0;
  for (const Eigen::Vector3i& t : world_mesh.triangles) {
    const Eigen::Vector3d &a = world_mesh.vertices[t[0]], &b = world_mesh.vertices[t[1]], &c = world_mesh.vertices[t[2]];
    total += 0.5 * (b - a).cross(c - a).norm();
    cumulative_area.push_back(total);
  }
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Eigen::Vector3d> seen;
  for (int i = 0; i < count; ++i) {
    const auto it = std::lower_bound(cumulative_area.begin(), cumulative_area.end(), unit(rng) * total);
    const Eigen::Vector3i& t = world_mesh.triangles[std::min<std::size_t>(it - cumulative_area.begin(), cumulative_area.size() - 1)];
    double r1 = unit(rng), r2 = unit(rng);
    if (r1 + r2 > 1) r1 = 1 - r1, r2 = 1 - r2;  // fold the square onto the triangle: uniform
    const Eigen::Vector3d &a = world_mesh.vertices[t[0]], &b = world_mesh.vertices[t[1]], &c = world_mesh.vertices[t[2]];
    const Eigen::Vector3d p = a + r1 * (b - a) + r2 * (c - a), outward = (b - a).cross(c - a);
    for (const SeenView& v : views) {
      // A face turned away from the camera is not seen, even where its depth is within the
      // tolerance of what was (just under a rim).
      if (!v.frame || outward.dot(v.world_T_camera.translation() - p) <= 0) continue;
      const Eigen::Vector3d pc = v.world_T_camera.inverse() * p;
      if (pc.z() <= v.camera.near_m) continue;
      const Eigen::Vector2d uv = v.camera.project(pc);
      const int col = static_cast<int>(std::floor(uv.x())), row = static_cast<int>(std::floor(uv.y()));
      if (col < 0 || row < 0 || col >= v.frame->width || row >= v.frame->height) continue;
      const std::size_t k = static_cast<std::size_t>(row) * v.frame->width + col;
      if (v.frame->target_mask[k] == 0 || !(v.frame->depth_m[k] > 0)) continue;
      if (std::abs(v.frame->depth_m[k] - pc.z()) <= depth_tolerance_m) {
        seen.push_back(p);
        break;
      }
    }
  }
  return seen;
}

DistanceStats distance_stats(std::vector<double>& values) {
  DistanceStats s;
  s.count = static_cast<int>(values.size());
  if (values.empty()) return s;
  auto quantile = [&](double q) {
    const std::size_t k = std::min(values.size() - 1, static_cast<std::size_t>(q * (values.size() - 1) + 0.5));
    std::nth_element(values.begin(), values.begin() + k, values.end());
    return values[k];
  };
  s.median_m = quantile(0.5);
  s.p90_m = quantile(0.9);
  return s;
}

TargetFidelity target_fidelity(const splat::GaussianMap& map, const robot::TriangleMesh& world_mesh,
                               const std::vector<Eigen::Vector3d>& seen_points, const TargetSelection& selection) {
  std::vector<Eigen::Vector3d> target;
  std::vector<double> sigmas;
  for (int i = 0; i < map.size(); ++i)
    if (sigmoid(map.target_logits[i]) > selection.min_target_probability &&
        sigmoid(map.opacity_logits[i]) > selection.min_opacity) {
      target.push_back(map.means.row(i).transpose().cast<double>());
      sigmas.push_back(std::exp(static_cast<double>(map.log_scales[i])));
    }
  TargetFidelity f;
  f.target_gaussians = static_cast<int>(target.size());
  f.target_sigma_median_m = distance_stats(sigmas).median_m;
  f.visible_surface_points = static_cast<int>(seen_points.size());
  std::vector<double> d;
  d.reserve(target.size());
  for (const Eigen::Vector3d& g : target) d.push_back(point_mesh_distance(g, world_mesh));
  f.map_to_surface = distance_stats(d);
  d.clear();
  if (!target.empty())
    for (const Eigen::Vector3d& p : seen_points) {
      double best = std::numeric_limits<double>::infinity();
      for (const Eigen::Vector3d& g : target) best = std::min(best, (g - p).squaredNorm());
      d.push_back(std::sqrt(best));
    }
  f.surface_to_map = distance_stats(d);
  return f;
}

bool mesh_in_frame(const robot::TriangleMesh& world_mesh, const camera::PinholeCamera& camera,
                   const geometry::Pose& world_T_camera) {
  const geometry::Pose camera_T_world = world_T_camera.inverse();
  for (const Eigen::Vector3d& v : world_mesh.vertices) {
    const Eigen::Vector3d pc = camera_T_world * v;
    if (pc.z() <= camera.near_m) return false;
    const Eigen::Vector2d uv = camera.project(pc);
    if (!(uv.x() >= 0 && uv.y() >= 0 && uv.x() <= camera.width && uv.y() <= camera.height)) return false;
  }
  return true;
}

}  // namespace agdds::map_bench
