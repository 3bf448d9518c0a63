#include "agdds/arm_sim/grasp_sampling.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

namespace agdds::arm_sim {
namespace {

struct WorldTriangle {
  Eigen::Vector3d a, b, c, n;  // n: outward unit normal
  double area;
};

// Möller-Trumbore; returns the ray parameter or a negative number for no hit.
double ray_triangle(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const WorldTriangle& t) {
  const Eigen::Vector3d e1 = t.b - t.a, e2 = t.c - t.a, p = d.cross(e2);
  const double det = e1.dot(p);
  if (std::abs(det) < 1e-14) return -1.0;
  const Eigen::Vector3d s = o - t.a;
  const double u = s.dot(p) / det;
  if (u < 0.0 || u > 1.0) return -1.0;
  const Eigen::Vector3d q = s.cross(e1);
  const double v = d.dot(q) / det;
  if (v < 0.0 || u + v > 1.0) return -1.0;
  return e2.dot(q) / det;
}

Eigen::Vector3d any_perpendicular(const Eigen::Vector3d& x) {
  const Eigen::Vector3d a = std::abs(x.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  return x.cross(a).normalized();
}

}  // namespace

std::vector<SampledGrasp> sample_antipodal_grasps(const Scene& scene, int object_id, const GraspSamplingOptions& o) {
  if (o.count < 0 || !(o.min_width_m >= 0) || !(o.max_width_m > o.min_width_m) || !(o.depth_max_m >= o.depth_min_m) ||
      !(o.antipodal_tolerance_rad > 0) || !(o.max_approach_tilt_rad > 0) || o.max_attempts_per_candidate < 1)
    throw std::invalid_argument("GraspSamplingOptions: need count >= 0, 0 <= min_width < max_width, depth_min <= depth_max, "
                                "positive tolerances and attempts");
  const SceneObject& obj = scene.object(object_id);
  // The contact parts (what the fingers touch in the trial), in the world frame.
  std::vector<WorldTriangle> tris;
  for (const auto& part : obj.model.parts)
    for (const auto& f : part.triangles) {
      WorldTriangle t;
      t.a = obj.world_T_object * part.vertices[f[0]];
      t.b = obj.world_T_object * part.vertices[f[1]];
      t.c = obj.world_T_object * part.vertices[f[2]];
      const Eigen::Vector3d n = (t.b - t.a).cross(t.c - t.a);
      t.area = 0.5 * n.norm();
      if (t.area < 1e-12) continue;
      t.n = n.normalized();
      tris.push_back(t);
    }
  if (tris.empty()) return {};
  std::vector<double> cumulative(tris.size());
  double total = 0.0;
  for (size_t i = 0; i < tris.size(); ++i) cumulative[i] = total += tris[i].area;

  std::mt19937_64 rng(o.seed * 0x9e3779b97f4a7c15ull + static_cast<std::uint64_t>(object_id));
  std::uniform_real_distribution<double> U(0.0, 1.0);
  const double cos_tol = std::cos(o.antipodal_tolerance_rad), cos_approach = std::cos(o.max_approach_tilt_rad);
  const Eigen::Vector3d down = -Eigen::Vector3d::UnitZ();
  std::vector<SampledGrasp> out;
  const long max_attempts = static_cast<long>(o.count) * o.max_attempts_per_candidate;
  for (long attempt = 0; attempt < max_attempts && static_cast<int>(out.size()) < o.count; ++attempt) {
    // Area-uniform surface point.
    const size_t k = std::min(tris.size() - 1, static_cast<size_t>(std::lower_bound(cumulative.begin(), cumulative.end(),
                                                                                     U(rng) * total) - cumulative.begin()));
    const WorldTriangle& t = tris[k];
    double u = U(rng), v = U(rng);
    if (u + v > 1.0) u = 1.0 - u, v = 1.0 - v;
    const Eigen::Vector3d p = t.a + u * (t.b - t.a) + v * (t.c - t.a);
    // Ray into the object, tilted a little off the inward normal.
    const double tilt = o.max_ray_tilt_rad * std::sqrt(U(rng)), spin = 2 * M_PI * U(rng);
    const Eigen::Vector3d e1 = any_perpendicular(t.n), e2 = t.n.cross(e1);
    const Eigen::Vector3d d = (-std::cos(tilt) * t.n + std::sin(tilt) * (std::cos(spin) * e1 + std::sin(spin) * e2)).normalized();
    // Parts may overlap: walk the hits in order, counting how deep inside the union the ray is;
    // it leaves the object where the count returns to zero.
    std::vector<std::pair<double, size_t>> hits;
    const Eigen::Vector3d origin = p + 1e-6 * d;
    for (size_t i = 0; i < tris.size(); ++i) {
      if (i == k) continue;
      const double s = ray_triangle(origin, d, tris[i]);
      if (s > 0) hits.emplace_back(s, i);
    }
    std::sort(hits.begin(), hits.end());
    int depth = 1;
    const WorldTriangle* exit = nullptr;
    double exit_s = 0;
    for (const auto& [s, i] : hits) {
      depth += tris[i].n.dot(d) > 0 ? -1 : 1;
      if (depth == 0) {
        exit = &tris[i];
        exit_s = s;
        break;
      }
    }
    if (!exit) continue;
    const Eigen::Vector3d q = origin + exit_s * d;
    const double width = (q - p).norm();
    if (width < o.min_width_m || width > o.max_width_m) continue;
    const Eigen::Vector3d x = (q - p) / width;
    if (-t.n.dot(x) < cos_tol || exit->n.dot(x) < cos_tol) continue;

    // Approach: the downward direction made perpendicular to x, turned about x by a random angle.
    Eigen::Vector3d z0 = down - down.dot(x) * x;
    z0 = z0.norm() < 1e-6 ? any_perpendicular(x) : z0.normalized();
    const double roll = (2 * U(rng) - 1) * o.max_approach_tilt_rad;
    const Eigen::Vector3d z = Eigen::AngleAxisd(roll, x) * z0;
    if (z.dot(down) < cos_approach) continue;
    const double depth_m = o.depth_min_m + (o.depth_max_m - o.depth_min_m) * U(rng);
    SampledGrasp g;
    g.world_T_tcp.linear().col(0) = x;
    g.world_T_tcp.linear().col(1) = z.cross(x);
    g.world_T_tcp.linear().col(2) = z;
    g.world_T_tcp.translation() = 0.5 * (p + q) + depth_m * z;
    g.width_m = width;
    g.contact_a = p;
    g.contact_b = q;
    // Open pads (8 cm apart) must not reach into the table: a deep grasp of a flat object is pulled
    // back along the approach until they clear it, within the depth range.
    double lowest = std::numeric_limits<double>::infinity();
    for (double sx : {-1.0, 1.0})
      for (double px : {0.04, 0.04 + o.pad_thickness_m})
        for (double sy : {-1.0, 1.0})
          for (double pz : {o.pad_z_max_m, o.pad_z_max_m - 0.054}) {
            const Eigen::Vector3d c = g.world_T_tcp * Eigen::Vector3d(sx * px, sy * o.pad_half_depth_m, pz);
            lowest = std::min(lowest, c.z() - (scene.table.top_z_m + o.table_clearance_m));
          }
    bool clear = lowest >= 0;
    if (!clear && z.z() < -0.2) {
      const double back = -lowest / -z.z();
      clear = depth_m - back >= o.depth_min_m;
      g.world_T_tcp.translation() -= back * z;
    }
    if (clear) out.push_back(g);
  }
  return out;
}

}  // namespace agdds::arm_sim
