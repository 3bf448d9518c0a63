#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "agdds/geometry/se3.hpp"

using namespace agdds::geometry;

TEST(So3, ExpOfLogIsIdentityMap) {
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int i = 0; i < 100; ++i) {
    Eigen::Vector3d w(n(rng), n(rng), n(rng));
    if (w.norm() > 3.0) w *= 3.0 / w.norm();  // keep angle below pi for a unique log
    const Eigen::Vector3d back = so3_log(so3_exp(w));
    EXPECT_LT((back - w).norm(), 1e-9) << w.transpose();
  }
}

TEST(So3, QuarterTurnAboutZ) {
  const Eigen::Matrix3d R = so3_exp(Eigen::Vector3d(0, 0, M_PI / 2));
  EXPECT_LT((R * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), 1e-12);
}

TEST(Se3, ExpOfLogRoundTrips) {
  std::mt19937 rng(11);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int i = 0; i < 100; ++i) {
    Eigen::Matrix<double, 6, 1> xi;
    for (int k = 0; k < 6; ++k) xi(k) = n(rng);
    if (xi.tail<3>().norm() > 3.0) xi.tail<3>() *= 3.0 / xi.tail<3>().norm();
    const Pose T = se3_exp(xi);
    EXPECT_LT((se3_log(T) - xi).norm(), 1e-8);
    EXPECT_NEAR(T.linear().determinant(), 1.0, 1e-12);
  }
}

TEST(LookAt, OpticalAxisPointsAtTargetAndImageUpIsWorldUp) {
  const Eigen::Vector3d eye(0.5, -0.4, 0.6), target(0.5, 0.0, 0.05);
  const Pose T = look_at(eye, target);
  const Eigen::Vector3d z = T.linear().col(2);
  EXPECT_LT((z - (target - eye).normalized()).norm(), 1e-12);
  // The image's "down" axis (camera y) must have a negative world-z component.
  EXPECT_LT(T.linear().col(1).z(), 0.0);
  EXPECT_NEAR(T.linear().determinant(), 1.0, 1e-12);
  // Straight down: degenerate up hint still gives a proper rotation.
  const Pose D = look_at(Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(0, 0, 0));
  EXPECT_NEAR(D.linear().determinant(), 1.0, 1e-12);
  EXPECT_LT((D.linear().col(2) - Eigen::Vector3d(0, 0, -1)).norm(), 1e-12);
}

TEST(Quaternion, ValidityCheckRejectsNanAndNonUnit) {
  EXPECT_TRUE(is_valid_unit_quaternion(1, 0, 0, 0));
  EXPECT_FALSE(is_valid_unit_quaternion(NAN, 0, 0, 0));
  EXPECT_FALSE(is_valid_unit_quaternion(2, 0, 0, 0));
  EXPECT_FALSE(is_valid_unit_quaternion(0, 0, 0, 0));
}

TEST(RotationDistance, MeasuresRelativeAngle) {
  const Pose a = Pose::Identity();
  Pose b = Pose::Identity();
  b.linear() = so3_exp(Eigen::Vector3d(0.3, 0, 0));
  EXPECT_NEAR(rotation_distance_rad(a, b), 0.3, 1e-12);
}
