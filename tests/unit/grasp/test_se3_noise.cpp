// Noise on SE(3): seeded and reproducible, with the requested spread in the left tangent, and
// rotations that are uniform on SO(3).

#include <gtest/gtest.h>

#include <cmath>

#include "agdds/grasp/se3_noise.hpp"

namespace agdds::grasp {
namespace {

TEST(Se3Noise, SameSeedGivesTheSameGrasps) {
  std::mt19937_64 a(42), b(42);
  Pose g = Pose::Identity();
  for (int i = 0; i < 10; ++i) {
    const Pose pa = perturb_grasp(g, 0.1, 0.01, a), pb = perturb_grasp(g, 0.1, 0.01, b);
    EXPECT_EQ(pa.matrix(), pb.matrix());
  }
}

TEST(Se3Noise, GivenSigmasThenTangentSpreadMatches) {
  std::mt19937_64 rng(1);
  Pose g = Pose::Identity();
  g.linear() = uniform_rotation(rng);
  g.translation() = Eigen::Vector3d(0.5, 0.1, 0.2);
  const int n = 20000;
  double sum_rot2 = 0.0, sum_t2 = 0.0;
  for (int i = 0; i < n; ++i) {
    const Pose p = perturb_grasp(g, 0.05, 0.02, rng);
    sum_rot2 += geometry::so3_log(p.linear() * g.linear().transpose()).squaredNorm();
    sum_t2 += (p.translation() - g.translation()).squaredNorm();
  }
  // E|n|^2 = 3 sigma^2 per part; 20000 draws give about 1 % standard error.
  EXPECT_NEAR(std::sqrt(sum_rot2 / (3 * n)), 0.05, 0.05 * 0.03);
  EXPECT_NEAR(std::sqrt(sum_t2 / (3 * n)), 0.02, 0.02 * 0.03);
}

TEST(Se3Noise, UniformRotationHasHaarMoments) {
  // Under the Haar measure E[R] = 0 and E[trace R] = 0; E[angle] = pi/2 + 2/pi.
  std::mt19937_64 rng(9);
  const int n = 20000;
  Eigen::Matrix3d mean = Eigen::Matrix3d::Zero();
  double mean_angle = 0.0;
  for (int i = 0; i < n; ++i) {
    const Eigen::Matrix3d R = uniform_rotation(rng);
    mean += R / n;
    mean_angle += geometry::so3_log(R).norm() / n;
  }
  EXPECT_LT(mean.cwiseAbs().maxCoeff(), 0.03);
  EXPECT_NEAR(mean_angle, M_PI / 2 + 2 / M_PI, 0.02);
}

TEST(Se3Noise, StreamSeedsDifferPerIndex) {
  EXPECT_NE(sample_stream_seed(1, 0), sample_stream_seed(1, 1));
  EXPECT_NE(sample_stream_seed(1, 0), sample_stream_seed(2, 0));
  EXPECT_EQ(sample_stream_seed(7, 3), sample_stream_seed(7, 3));
}

TEST(Se3Noise, NegativeSigmaIsRefused) {
  std::mt19937_64 rng(1);
  EXPECT_THROW(perturb_grasp(Pose::Identity(), -0.1, 0.0, rng), std::invalid_argument);
  EXPECT_THROW(perturb_grasp(Pose::Identity(), 0.0, NAN, rng), std::invalid_argument);
}

}  // namespace
}  // namespace agdds::grasp
