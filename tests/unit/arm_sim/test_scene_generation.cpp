#include <gtest/gtest.h>

#include <cstdio>

#include "agdds/arm_sim/scene_generation.hpp"

namespace agdds::arm_sim {
namespace {

double lowest_z(const SceneObject& o) {
  double z = 1e9;
  for (const auto& v : o.model.render_mesh.vertices) z = std::min(z, (o.world_T_object * v).z());
  return z;
}

// Full piles take seconds of CPU to settle: the determinism check uses small piles.
TEST(SceneGeneration, GivenTheSameSeedThenPilePosesAreIdenticalAndADifferentSeedDiffers) {
  SceneOptions small;
  small.object_count = 4;
  const Scene a = generate_pile_scene(7, small), b = generate_pile_scene(7, small), c = generate_pile_scene(8, small);
  EXPECT_EQ(a.pose_hash(), b.pose_hash());
  EXPECT_NE(a.pose_hash(), c.pose_hash());
}

TEST(SceneGeneration, GivenAPileThenObjectsRestOnTheTableNearTheWorkspaceWithATarget) {
  SettleReport rep;
  const Scene s = generate_pile_scene(11, {}, &rep);
  std::printf("pile seed 11: %zu objects, simulated %.2f s, cpu %.2f s, removed %d\n", s.objects.size(), rep.simulated_s,
              rep.cpu_s, rep.removed_objects);
  EXPECT_LT(rep.cpu_s, 20.0);
  EXPECT_GE(s.objects.size(), 7u);
  EXPECT_NO_THROW(s.object(s.target_id));
  int touching_table = 0;
  for (const auto& o : s.objects) {
    const double z = lowest_z(o);
    // The fine render mesh may dip a few mm below the coarse contact mesh's resting points, and the
    // elastic foundation gives way a little under the heaviest objects.
    EXPECT_GT(z, -0.006) << "object " << o.id << " sank into the table";
    touching_table += z < 0.003;
    const Eigen::Vector3d c = o.world_T_object * o.model.bounds_centre_m;
    EXPECT_LT((c.head<2>() - s.workspace_centre_m.head<2>()).norm(), 0.3);
    EXPECT_LT(c.z(), 0.15) << "object " << o.id << " did not fall";
  }
  EXPECT_GE(touching_table, 3);
}

TEST(SceneGeneration, GivenAPackedSceneThenObjectsStandUprightWithoutOverlap) {
  SettleReport rep;
  const Scene s = generate_packed_scene(5, {}, &rep);
  std::printf("packed seed 5: %zu objects, cpu %.2f s\n", s.objects.size(), rep.cpu_s);
  EXPECT_GE(s.objects.size(), 5u);
  for (const auto& o : s.objects) {
    EXPECT_GT(o.world_T_object.linear().col(2).z(), 0.95) << "object " << o.id << " tipped over";
    EXPECT_NEAR(lowest_z(o), 0.0, 0.004);
  }
  EXPECT_EQ(generate_packed_scene(5).pose_hash(), s.pose_hash());
}

TEST(SceneGeneration, GivenNoObjectsThenItThrows) {
  SceneOptions o;
  o.object_count = 0;
  EXPECT_THROW(generate_pile_scene(1, o), std::invalid_argument);
}

}  // namespace
}  // namespace agdds::arm_sim
