#include <gtest/gtest.h>

#include "agdds/arm_sim/grasp_sampling.hpp"
#include "agdds/arm_sim/scene_generation.hpp"

namespace agdds::arm_sim {
namespace {

// One 4 cm cube (coarse contact mesh = the cube's faces) on the table, the target.
Scene cube_scene() {
  Scene s;
  SceneObject box;
  box.id = 3;
  robot::TriangleMesh cube = robot::make_box_mesh({0.04, 0.04, 0.04}, 2);
  for (auto& v : cube.vertices) v.z() += 0.02;
  box.model.parts = {cube};
  box.model.render_mesh = cube;
  box.model.bounds_centre_m = Eigen::Vector3d(0, 0, 0.02);
  box.model.bounding_radius_m = 0.035;
  box.world_T_object.translation() = Eigen::Vector3d(0.5, 0.0, 0.0);
  s.objects.push_back(box);
  s.target_id = 3;
  return s;
}

TEST(GraspSampling, GivenACubeThenGraspsAreAntipodalFromAboveAndClearOfTheTable) {
  const Scene s = cube_scene();
  GraspSamplingOptions o;
  o.count = 40;
  const std::vector<SampledGrasp> grasps = sample_antipodal_grasps(s, 3, o);
  ASSERT_EQ(grasps.size(), 40u);
  for (const SampledGrasp& g : grasps) {
    const Eigen::Matrix3d R = g.world_T_tcp.linear();
    EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 1e-9);
    EXPECT_NEAR(R.determinant(), 1.0, 1e-9);
    // Closing axis along the contact pair; contacts on opposite cube faces (4 cm apart, rays
    // tilted by at most 0.2 rad: at most 4 / cos(0.2) cm).
    const Eigen::Vector3d ab = g.contact_b - g.contact_a;
    EXPECT_NEAR(std::abs(ab.normalized().dot(R.col(0))), 1.0, 1e-9);
    EXPECT_GT(g.width_m, 0.0399);
    EXPECT_LT(g.width_m, 0.0409);
    // Approach from above, within the allowed tilt.
    EXPECT_LT(R.col(2).z(), -std::cos(o.max_approach_tilt_rad) + 1e-9);
    // Fingertips (9 mm beyond the tcp, open) above the table.
    for (double sx : {-0.052, 0.052})
      EXPECT_GT((g.world_T_tcp * Eigen::Vector3d(sx, 0.0, 0.009)).z(), o.table_clearance_m - 1e-9);
    // The tcp lies on the approach line through the contacts' midpoint.
    const Eigen::Vector3d d = g.world_T_tcp.translation() - 0.5 * (g.contact_a + g.contact_b);
    EXPECT_LT((d - d.dot(R.col(2)) * R.col(2)).norm(), 1e-9);
  }
}

TEST(GraspSampling, GivenTheSameSeedThenCandidatesAreIdenticalAndAnotherSeedDiffers) {
  const Scene s = cube_scene();
  GraspSamplingOptions o;
  o.count = 10;
  const auto a = sample_antipodal_grasps(s, 3, o), b = sample_antipodal_grasps(s, 3, o);
  o.seed = 1;
  const auto c = sample_antipodal_grasps(s, 3, o);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) EXPECT_TRUE(a[i].world_T_tcp.matrix() == b[i].world_T_tcp.matrix());
  EXPECT_FALSE(a[0].world_T_tcp.matrix() == c[0].world_T_tcp.matrix());
}

TEST(GraspSampling, GivenEveryObjectFamilyThenCandidatesAreFound) {
  std::mt19937 rng(5);
  for (int f = 0; f < kObjectFamilyCount; ++f) {
    Scene s;
    SceneObject o;
    o.id = 0;
    o.model = make_object(static_cast<ObjectFamily>(f), rng);
    o.world_T_object.translation() = Eigen::Vector3d(0.5, 0, 0);
    s.objects.push_back(o);
    s.target_id = 0;
    GraspSamplingOptions opt;
    opt.count = 8;
    EXPECT_EQ(sample_antipodal_grasps(s, 0, opt).size(), 8u) << family_name(o.model.family);
  }
}

TEST(GraspSampling, GivenBadInputThenItThrows) {
  const Scene s = cube_scene();
  EXPECT_THROW(sample_antipodal_grasps(s, 42), std::out_of_range);
  GraspSamplingOptions o;
  o.max_width_m = 0.0;
  EXPECT_THROW(sample_antipodal_grasps(s, 3, o), std::invalid_argument);
}

}  // namespace
}  // namespace agdds::arm_sim
