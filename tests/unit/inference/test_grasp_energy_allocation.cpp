// Once its workspace has warmed, evaluating a grasp (forward, and backward into pose, point and
// parameter sinks) allocates nothing: counted by the operator new replacement of tests/support.

#include <gtest/gtest.h>

#include "agdds/inference/grasp_energy_model.hpp"
#include "agdds/testing/allocation_counter.hpp"
#include "inference_test_scenes.hpp"

namespace agdds::inference {
namespace {

TEST(GraspEnergyAllocation, WarmWorkspaceEvaluatesWithoutAllocating) {
  const GraspEnergyModel m(GraspEnergyArchitecture{}, 1);
  const ScenePoints s = test::synthetic_scene(512, 512);
  const ScenePointIndex index = m.make_index(s);
  const std::vector<Pose> grasps = test::grasps_near_target(20);
  GraspEnergyWorkspace ws(m.architecture());
  Vector6d pose = Vector6d::Zero();
  Eigen::Matrix3Xd d_target = Eigen::Matrix3Xd::Zero(3, 512), d_background = Eigen::Matrix3Xd::Zero(3, 512);
  Eigen::VectorXd d_parameters = Eigen::VectorXd::Zero(m.parameter_count());
  const LogitGradientSinks sinks{&pose, &d_target, &d_background, &d_parameters};
  for (const Pose& g : grasps) evaluate_grasp(m, index, g, 0.05, true, ws);  // warm-up
  long allocations = 0;
  int pairs = 0;
  {
    agdds::testing::AllocationCounter counter;
    for (const Pose& g : grasps) {
      evaluate_grasp(m, index, g, 0.05, true, ws);
      m.backward(index, g, 0.3, -0.2, ws, sinks);
      pairs += ws.pair_count();
    }
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_GT(pairs, 0);
}

}  // namespace
}  // namespace agdds::inference
