#include <gtest/gtest.h>

#include <cstdio>

#include "agdds/geometry/se3.hpp"
#include "agdds/arm_sim/scene_generation.hpp"
#include "agdds/arm_sim/arm_world.hpp"

namespace agdds::arm_sim {
namespace {

using geometry::Pose;

class ArmWorldTest : public ::testing::Test {
 protected:
  static WorldConfig config() {
    WorldConfig c;
    c.urdf_path = std::string(AGDDS_ARM_SIM_MODELS_DIR) + "/panda_like.urdf";
    c.camera = camera::PinholeCamera::from_horizontal_fov(160, 120, 1.5707963267948966);
    return c;
  }
  ArmWorld world{config()};
  Eigen::Vector3d target_centre() const {
    const SceneObject& t = world.scene()->object(world.scene()->target_id);
    return t.world_T_object * t.model.bounds_centre_m;
  }
};

TEST_F(ArmWorldTest, GivenAViewAboveThePileThenTheSimulatedArmTakesTheCameraThere) {
  ASSERT_TRUE(world.reset(SceneKind::kPile, 5, 10, -1));
  const Eigen::Vector3d t = target_centre();
  const Pose view = geometry::look_at(t + Eigen::Vector3d(-0.2, 0.1, 0.3), t, Eigen::Vector3d::UnitX());
  const Eigen::VectorXd q0 = world.q();
  const CameraMoveResult r = world.move_camera(view, true).value();
  ASSERT_TRUE(r.reached) << r.reason;
  std::printf("view move: %.2f s simulated, error %.2e m %.2e rad, via retreat %d\n", r.motion_time_s, r.position_error_m,
              r.rotation_error_rad, int(r.via_retreat));
  EXPECT_GT(r.motion_time_s, 0.2);
  EXPECT_LT(r.position_error_m, 1e-3);
  EXPECT_LT(r.rotation_error_rad, 5e-3);
  EXPECT_GT((world.q() - q0).norm(), 0.1);
  EXPECT_TRUE(world.camera_pose().isApprox(r.achieved_world_T_camera));
  ASSERT_TRUE(r.frame);
  EXPECT_GT(r.frame->valid_depth_ratio(), 0.8);  // the fingers and the table's edge return nothing
}

TEST_F(ArmWorldTest, GivenACameraPoseInsideAnObjectThenTheMoveIsRefusedAndTheArmStays) {
  ASSERT_TRUE(world.reset(SceneKind::kPile, 5, 10, -1));
  const Eigen::Vector3d t = target_centre();
  // The camera at the target's centre, looking down: the hand and fingers would be in the pile.
  const Pose inside = geometry::look_at(t, t - Eigen::Vector3d(0, 0, 0.3), Eigen::Vector3d::UnitX());
  const Eigen::VectorXd q0 = world.q();
  const CameraMoveResult r = world.move_camera(inside, true).value();
  EXPECT_FALSE(r.reached);
  EXPECT_NE(r.reason.find("collide"), std::string::npos) << r.reason;
  EXPECT_NE(r.reason.find("would come within"), std::string::npos) << r.reason;
  EXPECT_FALSE(r.frame);
  EXPECT_TRUE(world.q() == q0);
}

TEST_F(ArmWorldTest, GivenLowViewsAcrossThePileThenABlockedDirectPathGoesThroughTheReadyConfiguration) {
  ASSERT_TRUE(world.reset(SceneKind::kPile, 5, 10, -1));
  const Eigen::Vector3d c = world.scene()->workspace_centre_m;
  // Low views around the pile, moving to the opposite side each time: some direct joint paths
  // sweep the hand through the pile or the table.
  int via = 0, reached = 0;
  for (int k = 0; k < 8; ++k) {
    const double a = M_PI / 4 * k;
    const Eigen::Vector3d d(std::cos(a), std::sin(a), 0);
    const Pose from = geometry::look_at(c + 0.2 * d + Eigen::Vector3d(0, 0, 0.08), c + Eigen::Vector3d(0, 0, 0.03));
    const Pose to = geometry::look_at(c - 0.2 * d + Eigen::Vector3d(0, 0, 0.08), c + Eigen::Vector3d(0, 0, 0.03));
    if (!world.move_camera(from, false)->reached) continue;
    const CameraMoveResult r = world.move_camera(to, false).value();
    std::printf("view %d -> opposite: reached %d, via retreat %d, %.2f s %s\n", k, int(r.reached), int(r.via_retreat),
                r.motion_time_s, r.reason.c_str());
    reached += r.reached;
    via += r.reached && r.via_retreat;
    if (r.reached) {
      EXPECT_LT(r.position_error_m, 1e-3);
    }
  }
  EXPECT_GE(reached, 2);  // several low views facing the base are beyond the arm's reach
  EXPECT_GE(via, 1) << "no direct path was blocked";
}

TEST_F(ArmWorldTest, GivenGraspCandidatesThenTheFirstExecutableOneRunsAndTheWorldStaysAsItWas) {
  ASSERT_TRUE(world.reset(SceneKind::kSingle, 2, 1, -1));
  const SceneObject& o = world.scene()->objects[0];
  Pose top = Pose::Identity();
  top.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  top.translation() = target_centre();
  Pose far = top;
  far.translation() = Eigen::Vector3d(1.4, 0, 0.05);
  const auto hash = world.scene()->pose_hash();
  const Eigen::VectorXd q0 = world.q();
  const GraspExecution ex = world.execute_grasp({{far}, {top}}, 0.0).value();
  std::printf("grasp of a %s: candidate %d, %s (%s), transit %.2f s, %.2f s simulated in %.2f s wall\n",
              family_name(o.model.family), ex.executed_index, outcome_name(ex.trial.outcome), ex.trial.detail.c_str(),
              ex.transit_s, ex.simulated_s, ex.wall_s);
  ASSERT_EQ(ex.executed_index, 1) << ex.reason;
  ASSERT_EQ(ex.skipped.size(), 1u);
  EXPECT_NE(ex.skipped[0].find("candidate 0: pregrasp unreachable"), std::string::npos) << ex.skipped[0];
  EXPECT_GT(ex.transit_s, 0.2);
  EXPECT_NEAR(ex.simulated_s, ex.transit_s + ex.trial.simulated_s, 1e-9);
  EXPECT_EQ(world.scene()->pose_hash(), hash);
  EXPECT_TRUE(world.q() == q0);

  // The same checks without running: a plan whose transit starts where the arm is, or why not.
  const auto plan = world.plan_grasp({top}, 0.0);
  ASSERT_TRUE(plan) << plan.failure().reason;
  EXPECT_TRUE(plan->transit.front() == world.q());
  EXPECT_TRUE(plan->transit.back().isApprox(plan->grasp.q_pregrasp));
  const auto no_plan = world.plan_grasp({far}, 0.0);
  ASSERT_FALSE(no_plan);
  EXPECT_EQ(no_plan.failure().status, msg::STATUS_UNREACHABLE);
  EXPECT_NE(no_plan.failure().reason.find("pregrasp unreachable"), std::string::npos) << no_plan.failure().reason;

  const GraspExecution none = world.execute_grasp({{far}}, 0.0).value();
  EXPECT_EQ(none.executed_index, -1);
  EXPECT_NE(none.reason.find("pregrasp unreachable"), std::string::npos) << none.reason;
  EXPECT_EQ(world.execute_grasp({}, 0.0)->reason, "the candidate list is empty");
}

TEST_F(ArmWorldTest, GivenASceneBuiltElsewhereThenTheWorldTakesItAsItIs) {
  SceneOptions opts;
  opts.object_count = 4;
  const Scene packed = generate_packed_scene(3, opts);
  const Scene& s = world.set_scene(packed);
  EXPECT_EQ(s.pose_hash(), packed.pose_hash());
  EXPECT_TRUE(world.q() == ready_configuration(world.robot()));
  Scene empty;
  EXPECT_THROW(world.set_scene(empty), std::invalid_argument);
}

TEST_F(ArmWorldTest, GivenAGraspThatWouldPutTheWristIntoTheTableThenItIsSkipped) {
  ASSERT_TRUE(world.reset(SceneKind::kSingle, 2, 1, -1));
  // Approaching horizontally 1 cm above the table: the wrist behind the hand (link 6, 5 cm
  // radius) would be in the table already at the pregrasp.
  Pose side = Pose::Identity();
  side.linear().col(2) = Eigen::Vector3d(1, 0, 0);   // approach +x
  side.linear().col(0) = Eigen::Vector3d(0, 1, 0);   // closing along y
  side.linear().col(1) = side.linear().col(2).cross(side.linear().col(0));
  side.translation() = Eigen::Vector3d(0.5, 0.25, 0.01);
  const GraspExecution ex = world.execute_grasp({{side}}, 0.0).value();
  std::printf("side grasp at the table: %d %s\n", ex.executed_index, ex.reason.c_str());
  EXPECT_EQ(ex.executed_index, -1);
  EXPECT_NE(ex.reason.find("table"), std::string::npos) << ex.reason;
}

TEST_F(ArmWorldTest, GivenAResetToASeedSettledBeforeThenTheKeptSceneIsTheSameSceneAndTheArmStartsReady) {
  ASSERT_TRUE(world.reset(SceneKind::kPacked, 3, 4, -1));
  const std::uint64_t first = world.scene()->pose_hash();
  const Eigen::VectorXd ready = world.q();
  const Eigen::Vector3d t = target_centre();
  ASSERT_TRUE(world.move_camera(geometry::look_at(t + Eigen::Vector3d(-0.2, 0.1, 0.3), t, Eigen::Vector3d::UnitX()), false)
                  .value()
                  .reached);
  ASSERT_TRUE(world.reset(SceneKind::kPacked, 4, 4, -1));
  EXPECT_NE(world.scene()->pose_hash(), first);
  ASSERT_TRUE(world.reset(SceneKind::kPacked, 3, 4, -1));  // kept: not settled again
  EXPECT_EQ(world.scene()->pose_hash(), first);
  EXPECT_TRUE(world.q().isApprox(ready));
  ASSERT_TRUE(world.reset(SceneKind::kPacked, 3, 5, -1));  // another object count is another scene
  EXPECT_NE(world.scene()->pose_hash(), first);

  WorldConfig no_cache = config();
  no_cache.scene_cache_size = 0;
  ArmWorld fresh(no_cache);
  ASSERT_TRUE(fresh.reset(SceneKind::kPacked, 3, 4, -1));  // settled again: the same scene
  EXPECT_EQ(fresh.scene()->pose_hash(), first);
}

}  // namespace
}  // namespace agdds::arm_sim
