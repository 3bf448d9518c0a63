// Batch evaluation equals one-by-one evaluation, bitwise, for any thread count; the same seed
// gives the same model.

#include <gtest/gtest.h>

#include "agdds/inference/grasp_energy_model.hpp"
#include "agdds/splat/thread_pool.hpp"
#include "inference_test_scenes.hpp"

namespace agdds::inference {
namespace {

TEST(GraspEnergyBatch, BitwiseTheSameForOneTwoAndThreeThreads) {
  const GraspEnergyModel m(GraspEnergyArchitecture{}, 7);
  const ScenePoints s = test::synthetic_scene(512, 512);
  const ScenePointIndex index = m.make_index(s);
  const std::vector<Pose> grasps = test::grasps_near_target(64);
  std::vector<std::vector<GraspEvaluation>> runs;
  for (int threads : {1, 2, 3}) {
    splat::ThreadPool pool(threads);
    runs.push_back(evaluate_batch(m, index, grasps, 0.05, true, pool));
  }
  GraspEnergyWorkspace ws(m.architecture());
  for (size_t i = 0; i < grasps.size(); ++i) {
    const GraspEvaluation single = evaluate_grasp(m, index, grasps[i], 0.05, true, ws);
    for (const auto& run : runs) {
      EXPECT_EQ(run[i].logits.a_success, single.logits.a_success);
      EXPECT_EQ(run[i].logits.a_failure, single.logits.a_failure);
      EXPECT_EQ(run[i].d_energy_success_d_pose, single.d_energy_success_d_pose);
    }
  }
}

TEST(GraspEnergyBatch, SameSeedSameParametersOtherSeedOthers) {
  const GraspEnergyModel a(GraspEnergyArchitecture{}, 11), b(GraspEnergyArchitecture{}, 11), c(GraspEnergyArchitecture{}, 12);
  EXPECT_EQ(a.parameters(), b.parameters());
  EXPECT_NE(a.parameters(), c.parameters());
  EXPECT_EQ(a.parameters()(a.log_temperature_index()), 0.0);
}

TEST(GraspEnergyBatch, BadInputIsRefusedWithAReason) {
  const GraspEnergyModel m(GraspEnergyArchitecture{}, 7);
  const ScenePointIndex index = m.make_index(test::synthetic_scene(16, 16));
  splat::ThreadPool pool(1);
  Pose bad = Pose::Identity();
  bad.linear() *= 2.0;
  EXPECT_THROW(evaluate_batch(m, index, {bad}, 0.05, false, pool), std::invalid_argument);
  EXPECT_THROW(evaluate_batch(m, index, {Pose::Identity()}, 0.0, false, pool), std::invalid_argument);
  GraspEnergyArchitecture a;
  a.query_point_count = 20;
  EXPECT_THROW(GraspEnergyModel(a, 1), std::invalid_argument);
}

}  // namespace
}  // namespace agdds::inference
