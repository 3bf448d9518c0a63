// The SO(3) Jacobians are the first-order maps they claim to be: checked against central finite
// differences of so3_exp, and their closed-form inverses against matrix inversion.

#include <gtest/gtest.h>

#include <random>

#include "agdds/geometry/se3.hpp"

namespace agdds::geometry {
namespace {

std::vector<Eigen::Vector3d> test_rotation_vectors() {
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<Eigen::Vector3d> out = {Eigen::Vector3d::Zero(), Eigen::Vector3d(1e-7, -2e-7, 3e-8),
                                      Eigen::Vector3d(0, 0, 3.0)};
  for (int i = 0; i < 20; ++i) {
    Eigen::Vector3d w(n(rng), n(rng), n(rng));
    if (w.norm() > 3.0) w *= 3.0 / w.norm();
    out.push_back(w);
  }
  return out;
}

TEST(So3Jacobians, LeftJacobianMatchesCentralDifferencesOfExp) {
  const double h = 1e-6;
  for (const Eigen::Vector3d& w : test_rotation_vectors()) {
    const Eigen::Matrix3d J = so3_left_jacobian(w);
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d e = Eigen::Vector3d::Unit(k) * h;
      // so3_exp(w + e) so3_exp(w)^T = so3_exp(J e): its log divided by h is column k.
      const Eigen::Vector3d plus = so3_log(so3_exp(w + e) * so3_exp(w).transpose());
      const Eigen::Vector3d minus = so3_log(so3_exp(w - e) * so3_exp(w).transpose());
      EXPECT_LT(((plus - minus) / (2 * h) - J.col(k)).norm(), 1e-7) << w.transpose();
    }
  }
}

TEST(So3Jacobians, RightJacobianMatchesCentralDifferencesOfExp) {
  const double h = 1e-6;
  for (const Eigen::Vector3d& w : test_rotation_vectors()) {
    const Eigen::Matrix3d J = so3_right_jacobian(w);
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d e = Eigen::Vector3d::Unit(k) * h;
      const Eigen::Vector3d plus = so3_log(so3_exp(w).transpose() * so3_exp(w + e));
      const Eigen::Vector3d minus = so3_log(so3_exp(w).transpose() * so3_exp(w - e));
      EXPECT_LT(((plus - minus) / (2 * h) - J.col(k)).norm(), 1e-7) << w.transpose();
    }
  }
}

TEST(So3Jacobians, ClosedFormInversesInvert) {
  for (const Eigen::Vector3d& w : test_rotation_vectors()) {
    EXPECT_LT((so3_left_jacobian_inverse(w) * so3_left_jacobian(w) - Eigen::Matrix3d::Identity()).norm(), 1e-10);
    EXPECT_LT((so3_right_jacobian_inverse(w) * so3_right_jacobian(w) - Eigen::Matrix3d::Identity()).norm(), 1e-10);
  }
}

TEST(So3Jacobians, LogJacobianIsTheInverseRightJacobian) {
  // d log(R exp(d)) / d d at d = 0 is J_r^{-1}(log R): the derivative the denoising loss needs.
  const double h = 1e-6;
  for (const Eigen::Vector3d& w : test_rotation_vectors()) {
    if (w.norm() > 2.9) continue;  // log is not smooth near pi
    const Eigen::Matrix3d R = so3_exp(w);
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d e = Eigen::Vector3d::Unit(k) * h;
      const Eigen::Vector3d fd = (so3_log(R * so3_exp(e)) - so3_log(R * so3_exp(-e))) / (2 * h);
      EXPECT_LT((fd - so3_right_jacobian_inverse(w).col(k)).norm(), 1e-6) << w.transpose();
    }
  }
}

}  // namespace
}  // namespace agdds::geometry
