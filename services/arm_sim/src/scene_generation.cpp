#include "agdds/arm_sim/scene_generation.hpp"

#include <chrono>
#include <cmath>
#include <random>
#include <stdexcept>

#include "cpu_time.hpp"
#include "scene_settling.hpp"
#include "settled_scene_cache.hpp"

namespace agdds::arm_sim {
namespace {

double uniform(std::mt19937& rng, double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); }

Eigen::Quaterniond random_rotation(std::mt19937& rng) {
  // Shoemake's uniform quaternion from three uniforms.
  const double u1 = uniform(rng, 0, 1), u2 = uniform(rng, 0, 2 * M_PI), u3 = uniform(rng, 0, 2 * M_PI);
  const double a = std::sqrt(1 - u1), b = std::sqrt(u1);
  return Eigen::Quaterniond(b * std::cos(u3), a * std::sin(u2), a * std::cos(u2), b * std::sin(u3));
}

std::vector<SceneObject> draw_objects(std::mt19937& rng, int count) {
  std::vector<SceneObject> objs;
  for (int i = 0; i < count; ++i) {
    const auto family = static_cast<ObjectFamily>(std::uniform_int_distribution<int>(0, kObjectFamilyCount - 1)(rng));
    SceneObject o;
    o.id = i;
    o.model = make_object(family, rng);
    objs.push_back(std::move(o));
  }
  return objs;
}

// Removes objects that rolled away or fell off, and renumbers nothing (ids stay stable).
int remove_strays(Scene& scene, double keep_radius_m) {
  const size_t before = scene.objects.size();
  std::vector<SceneObject> kept;
  for (auto& o : scene.objects) {
    const Eigen::Vector3d c = o.world_T_object * o.model.bounds_centre_m;
    const bool on_table = c.z() > scene.table.top_z_m - 0.005;
    const bool near = (c.head<2>() - scene.workspace_centre_m.head<2>()).norm() <= keep_radius_m;
    if (on_table && near) kept.push_back(std::move(o));
  }
  scene.objects = std::move(kept);
  return static_cast<int>(before - scene.objects.size());
}

void choose_target(Scene& scene, std::mt19937& rng) {
  scene.target_id = scene.objects.empty()
                        ? -1
                        : scene.objects[std::uniform_int_distribution<size_t>(0, scene.objects.size() - 1)(rng)].id;
}

void check(const SceneOptions& o) {
  if (o.object_count < 1 || !(o.region_size_m > 0.05) || !(o.settle_with_box_s >= 0) || !(o.settle_without_box_s >= 0))
    throw std::invalid_argument("SceneOptions: need object_count >= 1, region_size_m > 0.05, settle times >= 0");
}

}  // namespace

Scene generate_pile_scene(std::uint64_t seed, const SceneOptions& opt, SettleReport* report) {
  check(opt);
  const double cpu0 = cpu_seconds();
  std::mt19937 rng(static_cast<std::mt19937::result_type>(seed ^ (seed >> 32)));
  Scene scene;
  scene.seed = seed;
  scene.kind = "pile";
  scene.objects = draw_objects(rng, opt.object_count);
  const Eigen::Vector2d c = scene.workspace_centre_m.head<2>();
  const double half = 0.5 * opt.region_size_m;

  // Drop poses: random orientation and xy in the box, heights stacked so no two bounding spheres
  // overlap (each object starts just above everything placed before it that it could touch).
  std::vector<std::pair<Eigen::Vector3d, double>> spheres;
  for (auto& o : scene.objects) {
    const double r = o.model.bounding_radius_m;
    const Eigen::Quaterniond q = random_rotation(rng);
    const double m = std::max(0.0, half - r);
    Eigen::Vector3d centre(c.x() + uniform(rng, -m, m), c.y() + uniform(rng, -m, m), scene.table.top_z_m + r + 0.002);
    for (const auto& [sc, sr] : spheres) {
      const double dxy = (centre.head<2>() - sc.head<2>()).norm();
      if (dxy < r + sr) centre.z() = std::max(centre.z(), sc.z() + std::sqrt((r + sr) * (r + sr) - dxy * dxy) + 0.002);
    }
    spheres.emplace_back(centre, r);
    // world_T_object places the bounds centre at `centre`.
    o.world_T_object = Pose::Identity();
    o.world_T_object.linear() = q.toRotationMatrix();
    o.world_T_object.translation() = centre - o.world_T_object.linear() * o.model.bounds_centre_m;
  }

  SettleReport rep;
  const std::uint64_t key = settle_key(scene, opt);
  if (!load_settled_scene(opt.cache_dir, key, scene, rep)) {
    SettleOptions s;
    s.cancelled = opt.cancelled;
    s.walls = true;
    s.wall_min_xy = c - Eigen::Vector2d::Constant(half);
    s.wall_max_xy = c + Eigen::Vector2d::Constant(half);
    s.max_time_s = opt.settle_with_box_s;
    rep.simulated_s = settle_objects(scene.objects, scene.table, s);
    s.walls = false;
    s.max_time_s = opt.settle_without_box_s;
    rep.simulated_s += settle_objects(scene.objects, scene.table, s);
    rep.removed_objects = remove_strays(scene, opt.keep_radius_m);
    choose_target(scene, rng);
    rep.cpu_s = cpu_seconds() - cpu0;
    store_settled_scene(opt.cache_dir, key, scene, rep);
  }
  rep.cpu_s = cpu_seconds() - cpu0;
  if (report) *report = rep;
  return scene;
}

Scene generate_packed_scene(std::uint64_t seed, const SceneOptions& opt, SettleReport* report) {
  check(opt);
  const double cpu0 = cpu_seconds();
  std::mt19937 rng(static_cast<std::mt19937::result_type>(seed ^ (seed >> 32)) + 0x9e3779b9u);
  Scene scene;
  scene.seed = seed;
  scene.kind = "packed";
  std::vector<SceneObject> candidates = draw_objects(rng, opt.object_count);
  const Eigen::Vector2d c = scene.workspace_centre_m.head<2>();
  const double half = 0.5 * opt.region_size_m;
  std::vector<std::pair<Eigen::Vector2d, double>> circles;
  for (auto& o : candidates) {
    const double r = o.model.footprint_radius_m + 0.004;  // a few mm between neighbours
    for (int attempt = 0; attempt < 60; ++attempt) {
      const double m = std::max(0.0, half - r);
      const Eigen::Vector2d xy(c.x() + uniform(rng, -m, m), c.y() + uniform(rng, -m, m));
      bool free = true;
      for (const auto& [cc, cr] : circles) free = free && (xy - cc).norm() >= r + cr;
      if (!free) continue;
      circles.emplace_back(xy, r);
      o.world_T_object = Pose(Eigen::AngleAxisd(uniform(rng, -M_PI, M_PI), Eigen::Vector3d::UnitZ()));
      o.world_T_object.translation() = Eigen::Vector3d(xy.x(), xy.y(), scene.table.top_z_m + 0.001);
      scene.objects.push_back(std::move(o));
      break;
    }
  }
  const int unplaced = opt.object_count - static_cast<int>(scene.objects.size());
  SettleReport rep;
  const std::uint64_t key = settle_key(scene, opt);
  if (!load_settled_scene(opt.cache_dir, key, scene, rep)) {
    SettleOptions s;
    s.cancelled = opt.cancelled;
    s.max_time_s = opt.settle_without_box_s * 0.5;
    rep.simulated_s = settle_objects(scene.objects, scene.table, s);
    rep.removed_objects = remove_strays(scene, opt.keep_radius_m) + unplaced;
    choose_target(scene, rng);
    rep.cpu_s = cpu_seconds() - cpu0;
    store_settled_scene(opt.cache_dir, key, scene, rep);
  }
  rep.cpu_s = cpu_seconds() - cpu0;
  if (report) *report = rep;
  return scene;
}

}  // namespace agdds::arm_sim
