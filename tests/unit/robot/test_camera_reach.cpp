#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <map>
#include <random>

#include "agdds/geometry/se3.hpp"
#include "agdds/robot/camera_reach.hpp"
#include "agdds/views/candidate_views.hpp"

namespace agdds::robot {
namespace {

class CameraReachTest : public ::testing::Test {
 protected:
  CameraReach reach{AGDDS_ARM_URDF};
  const Eigen::Vector3d target{0.5, 0.0, 0.05};
};

TEST_F(CameraReachTest, GivenTheReadyCameraPoseOrAViewInFrontOfTheArmThenReachable) {
  const Pose ready = reach.model().link_pose(panda_ready_q(reach.model()), reach.camera_link());
  EXPECT_EQ(reach.reason(ready), "");
  // The episode's first fixed view: 0.4 m from the target on the robot's side, 45 degrees up.
  EXPECT_EQ(reach.reason(views::sphere_view(target, 0.4, M_PI / 4, M_PI)), "");
  EXPECT_EQ(reach.reason(views::sphere_view(target, 0.35, M_PI / 6, M_PI / 2)), "");
}

TEST_F(CameraReachTest, GivenPosesTheArmCannotTakeThenTheReasonSaysWhy) {
  // 2 m away and below the table: outside the workspace, before any IK.
  EXPECT_EQ(reach.reason(geometry::look_at({2.0, 0.0, 0.3}, target)), CameraReach::kOutsideWorkspace);
  EXPECT_EQ(reach.reason(geometry::look_at({0.4, 0.0, -0.1}, target)), CameraReach::kOutsideWorkspace);
  EXPECT_NE(reach.workspace_reason(geometry::look_at({2.0, 0.0, 0.3}, target)).find("outside the workspace"),
            std::string::npos);
  // Inside the workspace sphere but 0.98 m from the shoulder (arm_sim's contract case).
  EXPECT_EQ(reach.reason(geometry::look_at({0.95, 0.0, 0.1}, {0.95, 0.0, 0.0}, Eigen::Vector3d::UnitX())),
            CameraReach::kNoIkSolution);
  Pose nan = Pose::Identity();
  nan.translation().x() = NAN;
  EXPECT_EQ(reach.reason(nan), "the pose is not a rigid transform");
}

TEST_F(CameraReachTest, GivenACameraJustAboveTheTableThenTheArmHitsTheTable) {
  // Camera 1 cm above the table looking along it: the wrist and hand reach below the table top.
  const Pose low = geometry::look_at({0.45, 0.0, 0.01}, {0.8, 0.0, 0.01}, Eigen::Vector3d::UnitZ());
  const std::string why = reach.reason(low);
  EXPECT_TRUE(why == CameraReach::kHitsTable || why == CameraReach::kNoIkSolution) << why;
  std::printf("[ figures  ] camera 1 cm above the table: %s\n", why.c_str());
  CameraReachSettings no_table;
  no_table.check_table = false;
  CameraReach loose(AGDDS_ARM_URDF, no_table);
  if (why == CameraReach::kHitsTable) EXPECT_EQ(loose.reason(low), "") << "only the table refused it";
  // A table 20 cm higher refuses the same ready-configuration camera that was fine at z = 0.
  const Pose ready = reach.model().link_pose(panda_ready_q(reach.model()), reach.camera_link());
  reach.set_table_z(ready.translation().z() - 0.02);
  EXPECT_EQ(reach.reason(ready), CameraReach::kHitsTable);
  reach.set_table_z(ready.translation().z() + 0.01);
  EXPECT_EQ(reach.reason(ready), CameraReach::kOutsideWorkspace);
}

TEST_F(CameraReachTest, TheSelectionsCandidatesAroundATableTargetAndTheTimePerCheck) {
  std::mt19937 rng(7);
  const std::vector<Pose> poses = views::sample_candidate_views(target, 192, rng);
  std::map<std::string, int> reasons;
  int reachable = 0;
  double reachable_s = 0, refused_s = 0;
  for (const Pose& p : poses) {
    const auto t0 = std::chrono::steady_clock::now();
    const std::string why = reach.reason(p);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (why.empty()) ++reachable, reachable_s += s; else ++reasons[why], refused_s += s;
  }
  const double s = reachable_s + refused_s;
  std::printf("[ figures  ] CameraReach over 192 candidates around (0.5, 0, 0.05), seed 7: %d reachable, %.2f ms per "
              "check (%.3f s in all; %.2f ms per reachable, %.2f ms per refused)\n",
              reachable, 1e3 * s / 192, s, 1e3 * reachable_s / std::max(1, reachable),
              1e3 * refused_s / std::max(1, 192 - reachable));
  for (const auto& [why, n] : reasons) std::printf("[ figures  ]   %d: %s\n", n, why.c_str());
  EXPECT_GT(reachable, 96) << "most views around a target in front of the arm are reachable";
  // Deterministic: the same verdicts again.
  for (int i = 0; i < 8; ++i) EXPECT_EQ(reach.reason(poses[i]), CameraReach(AGDDS_ARM_URDF).reason(poses[i]));
}

}  // namespace
}  // namespace agdds::robot
