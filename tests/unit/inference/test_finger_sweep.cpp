// The fingers' sweep of the inference library (grasp_inference.hpp): the predicted opening width
// of the target points between the fingers, and the grown-sweep test behind training's empty-grasp
// negatives, on points placed by hand in the tcp frame of a turned and moved grasp.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "agdds/grasp/gripper.hpp"
#include "agdds/inference/grasp_inference.hpp"

namespace agdds::inference {
namespace {

using G = grasp::PandaLikeGripper;

// A grasp away from the identity, so a frame mix-up shows.
Pose test_grasp() {
  return grasp::make_tcp_frame({0.1, -0.05, 0.2}, Eigen::Vector3d(0.3, -0.2, -1.0).normalized(), {0.0, 1.0, 0.0});
}

Eigen::Matrix3Xd in_parent(const Pose& parent_T_tcp, std::initializer_list<Eigen::Vector3d> tcp_points) {
  Eigen::Matrix3Xd out(3, static_cast<Eigen::Index>(tcp_points.size()));
  Eigen::Index k = 0;
  for (const Eigen::Vector3d& p : tcp_points) out.col(k++) = parent_T_tcp * p;
  return out;
}

TEST(FingerSweep, GivenPointsBetweenTheFingersThenTheWidthIsTheirExtentAlongTheClosingAxis) {
  const Pose g = test_grasp();
  ScenePoints points;
  points.target = in_parent(g, {{-0.012, 0.0, 0.0}, {0.019, 0.004, -0.02}, {0.0, 0.0, 0.0},
                                {0.03, 0.02, 0.0} /* beside the fingers: |y| > 1 cm */,
                                {0.0, 0.0, G::kFingerBaseZM - 0.01} /* behind the finger joints */});
  EXPECT_NEAR(predicted_width_m(points, g), 0.031, 1e-12);
  points.target = in_parent(g, {{0.0, 0.02, 0.0}, {0.0, 0.0, 0.02}});
  EXPECT_EQ(predicted_width_m(points, g), 0.0) << "none inside: beside the fingers and beyond their tips";
}

TEST(FingerSweep, GivenAMarginThenPointsThatCloseToTheSweepCount) {
  const Pose g = test_grasp();
  const Eigen::Matrix3Xd beside = in_parent(g, {{0.0, 0.5 * G::kFingerWidthM + 0.006, 0.0}});
  EXPECT_FALSE(finger_sweep_holds_any(beside, g, 0.0));
  EXPECT_FALSE(finger_sweep_holds_any(beside, g, 0.005));
  EXPECT_TRUE(finger_sweep_holds_any(beside, g, 0.007));
  const Eigen::Matrix3Xd beyond_stroke = in_parent(g, {{G::kFingerStrokeM + 0.004, 0.0, 0.0}});
  EXPECT_FALSE(finger_sweep_holds_any(beyond_stroke, g, 0.0));
  EXPECT_TRUE(finger_sweep_holds_any(beyond_stroke, g, 0.005));
  const Eigen::Matrix3Xd mixed = in_parent(g, {{0.0, 0.3, 0.0}, {0.01, 0.0, -0.01}});
  EXPECT_TRUE(finger_sweep_holds_any(mixed, g, 0.0)) << "one point inside is enough";
  EXPECT_FALSE(finger_sweep_holds_any(Eigen::Matrix3Xd(3, 0), g, 0.01));
}

}  // namespace
}  // namespace agdds::inference
