// Grasp coordinates round-trip (exp(log(g)) = g) in both charts, and the sampler's tangent step
// moves a grasp the way its documented gradient convention says.

#include <gtest/gtest.h>

#include <random>

#include "agdds/grasp/grasp_coordinates.hpp"
#include "agdds/grasp/se3_noise.hpp"

namespace agdds::grasp {
namespace {

std::vector<Pose> random_grasps(int n) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> t(0.0, 0.1);
  std::vector<Pose> out;
  for (int i = 0; i < n; ++i) {
    Pose g = Pose::Identity();
    g.linear() = uniform_rotation(rng);
    g.translation() = Eigen::Vector3d(t(rng), t(rng), t(rng));
    if (geometry::so3_log(g.linear()).norm() < 3.1) out.push_back(g);  // unique log below pi
  }
  return out;
}

double pose_distance(const Pose& a, const Pose& b) { return (a.matrix() - b.matrix()).norm(); }

TEST(GraspCoordinates, Se3ExpOfScaledLogIsTheGrasp) {
  for (const Pose& g : random_grasps(200)) {
    for (double s : {1.0, 8.0, 3.5}) EXPECT_LT(pose_distance(se3_exp_scaled(se3_log_scaled(g, s), s), g), 1e-9);
  }
}

TEST(GraspCoordinates, ScaledLogIsTheLogWithTranslationTimesScale) {
  const Pose g = random_grasps(1).front();
  const Vector6d a = geometry::se3_log(g), b = se3_log_scaled(g, 8.0);
  EXPECT_LT((b.head<3>() - 8.0 * a.head<3>()).norm(), 1e-12);
  EXPECT_LT((b.tail<3>() - a.tail<3>()).norm(), 1e-12);
}

TEST(GraspCoordinates, ProductChartRoundTripsAndScalesTranslation) {
  for (const Pose& g : random_grasps(200)) {
    const Vector6d x = grasp_log(g, 8.0);
    EXPECT_LT((x.head<3>() - 8.0 * g.translation()).norm(), 1e-12);
    EXPECT_LT(pose_distance(grasp_exp(x, 8.0), g), 1e-9);
  }
}

TEST(GraspCoordinates, StepRotatesOnTheLeftAndMovesByScaledTranslation) {
  const Pose g = random_grasps(1).front();
  Vector6d d;
  d << 0.8, -0.4, 0.16, 0.0, 0.0, 0.5;
  const Pose s = apply_grasp_step(g, d, 8.0);
  EXPECT_LT((s.translation() - g.translation() - Eigen::Vector3d(0.1, -0.05, 0.02)).norm(), 1e-12);
  EXPECT_LT((s.linear() - geometry::so3_exp(Eigen::Vector3d(0, 0, 0.5)) * g.linear()).norm(), 1e-12);
}

TEST(GraspCoordinates, NonPositiveScaleIsRefused) {
  EXPECT_THROW(grasp_log(Pose::Identity(), 0.0), std::invalid_argument);
  EXPECT_THROW(se3_exp_scaled(Vector6d::Zero(), -1.0), std::invalid_argument);
}

}  // namespace
}  // namespace agdds::grasp
