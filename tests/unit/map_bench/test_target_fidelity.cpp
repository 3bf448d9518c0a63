// The target-fidelity metrics of agdds_map_bench (tools/map_bench/target_fidelity.hpp) on cases
// whose distances are known: a point against a triangle (and against dense samples of it), a box
// mesh, the part of a box a camera above it sees, and maps placed at known offsets from the box.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "agdds/arm_sim/rgbd_renderer.hpp"
#include "target_fidelity.hpp"

namespace agdds::map_bench {
namespace {

TEST(TargetFidelity, PointTriangleDistanceIsTheFaceTheEdgeOrTheVertex) {
  const Eigen::Vector3d a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
  EXPECT_NEAR(point_triangle_distance({0.2, 0.2, 0.3}, a, b, c), 0.3, 1e-12);            // over the face
  EXPECT_NEAR(point_triangle_distance({0.5, -0.4, 0.3}, a, b, c), 0.5, 1e-12);           // beside edge ab
  EXPECT_NEAR(point_triangle_distance({-0.3, -0.4, 0}, a, b, c), 0.5, 1e-12);            // beyond vertex a
  EXPECT_NEAR(point_triangle_distance({1, 1, 0}, a, b, c), std::sqrt(0.5), 1e-12);       // beyond edge bc
  EXPECT_NEAR(point_triangle_distance({2, 0, 0}, a, b, c), 1.0, 1e-12);                  // beyond vertex b
  // Random triangles and points: never more than the nearest of dense samples, and close to it.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Vector3d p(u(rng), u(rng), u(rng)), ta(u(rng), u(rng), u(rng)), tb(u(rng), u(rng), u(rng)),
        tc(u(rng), u(rng), u(rng));
    const double d = point_triangle_distance(p, ta, tb, tc);
    double sampled = 1e9;
    const int n = 200;
    for (int i = 0; i <= n; ++i)
      for (int j = 0; i + j <= n; ++j)
        sampled = std::min(sampled, (p - (ta + (tb - ta) * i / n + (tc - ta) * j / n)).norm());
    EXPECT_LE(d, sampled + 1e-12) << trial;
    EXPECT_NEAR(d, sampled, 0.02) << trial;
  }
}

TEST(TargetFidelity, PointMeshDistanceOfABox) {
  const robot::TriangleMesh box = robot::make_box_mesh({0.04, 0.04, 0.04}, 4);
  EXPECT_NEAR(point_mesh_distance({0, 0, 0}, box), 0.02, 1e-12);  // the centre, 2 cm from every face
  EXPECT_NEAR(point_mesh_distance({0.005, 0.003, 0.03}, box), 0.01, 1e-12);
  EXPECT_NEAR(point_mesh_distance({0.03, 0.03, 0}, box), std::sqrt(2) * 0.01, 1e-12);  // off an edge
  EXPECT_THROW(point_mesh_distance({0, 0, 0}, robot::TriangleMesh{}), std::invalid_argument);
}

// A 4 cm cube on the origin seen from 0.3 m straight above: only its top face is seen.
struct CubeFromAbove {
  robot::TriangleMesh cube = robot::make_box_mesh({0.04, 0.04, 0.04}, 4);
  camera::PinholeCamera camera = camera::PinholeCamera::from_horizontal_fov(160, 120, M_PI / 2);
  geometry::Pose world_T_camera = geometry::look_at({0, 0, 0.3}, {0, 0, 0}, Eigen::Vector3d::UnitX());
  frames::RgbdFrame frame;
  CubeFromAbove() {
    arm_sim::RenderItem item;
    item.mesh = &cube;
    item.instance = arm_sim::kInstanceFirstObject;
    frame = arm_sim::render_rgbd({item}, camera, world_T_camera, arm_sim::kInstanceFirstObject);
  }
};

TEST(TargetFidelity, OnlyTheSurfaceAViewSawIsKept) {
  const CubeFromAbove s;
  const std::vector<SeenView> views{{s.camera, s.world_T_camera, &s.frame}};
  const auto seen = seen_surface_points(s.cube, views, 6000, 3);
  // The top face is a sixth of the area (about 1000 of 6000); the side faces, seen edge-on, and
  // the points just under the rim, whose depth is within the tolerance of the rim's, are not.
  EXPECT_GT(seen.size(), 900u);
  EXPECT_LT(seen.size(), 1100u);
  for (const auto& p : seen) ASSERT_NEAR(p.z(), 0.02, 1e-9) << p.transpose();
  EXPECT_EQ(seen_surface_points(s.cube, views, 6000, 3), seen) << "seeded: the same points";
  EXPECT_TRUE(seen_surface_points(s.cube, {}, 6000, 3).empty()) << "no view, nothing seen";
}

splat::GaussianMap map_of(const std::vector<Eigen::Vector3d>& means, float target_logit, float opacity_logit) {
  splat::GaussianMap m;
  m.set_zero(static_cast<int>(means.size()));
  for (int i = 0; i < m.size(); ++i) {
    m.means.row(i) = means[i].cast<float>().transpose();
    m.target_logits[i] = target_logit;
    m.opacity_logits[i] = opacity_logit;
  }
  return m;
}

TEST(TargetFidelity, BothDirectionsOfAMapAtAKnownOffset) {
  const CubeFromAbove s;
  const auto seen = seen_surface_points(s.cube, {{s.camera, s.world_T_camera, &s.frame}}, 6000, 3);
  // Target Gaussians 2 mm above the top face on a 5 mm grid; a floater and a low-opacity one far
  // off that the metric must leave out (the grasp model's selection).
  std::vector<Eigen::Vector3d> means;
  for (double x = -0.0175; x < 0.02; x += 0.005)
    for (double y = -0.0175; y < 0.02; y += 0.005) means.emplace_back(x, y, 0.022);
  splat::GaussianMap map = map_of(means, 4.0f, 4.0f);
  const splat::GaussianMap background = map_of({{0.3, 0.3, 0.3}}, -4.0f, 4.0f), faint = map_of({{0.3, 0, 0}}, 4.0f, -3.0f);
  splat::GaussianMap all;
  all.resize(map.size() + 2);
  all.means << map.means, background.means, faint.means;
  all.log_scales.setZero();
  all.log_scales.tail(2).setConstant(3.0f);
  all.colors.setZero();
  all.target_logits << map.target_logits, background.target_logits, faint.target_logits;
  all.opacity_logits << map.opacity_logits, background.opacity_logits, faint.opacity_logits;

  const TargetFidelity f = target_fidelity(all, s.cube, seen);
  EXPECT_EQ(f.target_gaussians, 64);
  EXPECT_DOUBLE_EQ(f.target_sigma_median_m, 1.0) << "log scale 0: sigma 1 (the floater's and the faint one's left out)";
  EXPECT_EQ(f.visible_surface_points, static_cast<int>(seen.size()));
  EXPECT_NEAR(f.map_to_surface.median_m, 0.002, 1e-6);
  EXPECT_NEAR(f.map_to_surface.p90_m, 0.002, 1e-6);
  // A seen point is at most half a grid diagonal (3.5 mm) across from the nearest Gaussian, plus
  // the 2 mm height: median sqrt(2^2 + ~1.8^2) ~ 2.7 mm.
  EXPECT_GT(f.surface_to_map.median_m, 0.002);
  EXPECT_LT(f.surface_to_map.median_m, 0.0035);
  EXPECT_LT(f.surface_to_map.p90_m, std::sqrt(0.002 * 0.002 + 2 * 0.0025 * 0.0025) + 1e-6);

  // No target Gaussian: nothing measured either way, and no crash.
  const TargetFidelity none = target_fidelity(background, s.cube, seen);
  EXPECT_EQ(none.target_gaussians, 0);
  EXPECT_EQ(none.map_to_surface.count, 0);
  EXPECT_EQ(none.surface_to_map.count, 0);
}

TEST(TargetFidelity, MeshInFrameWhenEveryVertexIsImaged) {
  const CubeFromAbove s;
  EXPECT_TRUE(mesh_in_frame(s.cube, s.camera, s.world_T_camera));
  // At 0.3 m a 90 degree camera sees +-0.3 m across: a cube 0.28 m off-centre pokes out.
  robot::TriangleMesh off;
  off.append(s.cube, geometry::Pose(Eigen::Translation3d(0.0, 0.28, 0.0)));
  EXPECT_FALSE(mesh_in_frame(off, s.camera, s.world_T_camera));
  const geometry::Pose away = geometry::look_at({0, 0, 0.3}, {0, 0, 1}, Eigen::Vector3d::UnitX());
  EXPECT_FALSE(mesh_in_frame(s.cube, s.camera, away)) << "behind the camera";
  EXPECT_FALSE(mesh_in_frame(s.cube, camera::PinholeCamera::from_horizontal_fov(160, 120, 0.05), s.world_T_camera))
      << "a narrow lens sees the middle of the top face only";
}

TEST(TargetFidelity, DistanceStatsMedianAndP90) {
  std::vector<double> v;
  for (int i = 10; i >= 0; --i) v.push_back(i);
  const DistanceStats s = distance_stats(v);
  EXPECT_EQ(s.count, 11);
  EXPECT_DOUBLE_EQ(s.median_m, 5);
  EXPECT_DOUBLE_EQ(s.p90_m, 9);
  std::vector<double> empty;
  EXPECT_EQ(distance_stats(empty).count, 0);
}

}  // namespace
}  // namespace agdds::map_bench
