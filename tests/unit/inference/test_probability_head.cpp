// The heads are exactly those of docs/method.md and their partials match central differences.

#include <gtest/gtest.h>

#include <cmath>

#include "agdds/inference/grasp_probability_head.hpp"

namespace agdds::inference {
namespace {

TEST(ProbabilityHead, UnnormalizedLeavesMassForNeither) {
  const double a = 0.7, b = -0.3;
  const GraspHeadOutput o = evaluate_head(a, b, 0.0, ProbabilityHead::kUnnormalized);
  const double Z = std::exp(a) + std::exp(b) + 2.0;
  EXPECT_NEAR(o.p_success, std::exp(a) / Z, 1e-15);
  EXPECT_NEAR(o.p_failure, std::exp(b) / Z, 1e-15);
  EXPECT_NEAR(1.0 - o.p_success - o.p_failure, 2.0 / Z, 1e-15);
}

TEST(ProbabilityHead, NormalizedSumsToOne) {
  const double a = 0.7, b = -0.3;
  const GraspHeadOutput o = evaluate_head(a, b, 0.0, ProbabilityHead::kNormalized);
  const double Z = std::exp(a) + std::exp(b) + 2.0;
  EXPECT_NEAR(o.p_success, (std::exp(a) + 1.0) / Z, 1e-15);
  EXPECT_NEAR(o.p_success + o.p_failure, 1.0, 1e-15);
}

TEST(ProbabilityHead, EnergiesAreMinusTemperatureTimesLogProbability) {
  const GraspHeadOutput o = evaluate_head(1.2, 0.4, 0.6, ProbabilityHead::kUnnormalized);
  EXPECT_NEAR(o.energy_success, -std::exp(0.6) * std::log(o.p_success), 1e-13);
  EXPECT_NEAR(o.energy_failure, -std::exp(0.6) * std::log(o.p_failure), 1e-13);
  EXPECT_NEAR(o.entropy, -o.p_success * std::log(o.p_success) - (1 - o.p_success) * std::log(1 - o.p_success), 1e-15);
}

TEST(ProbabilityHead, LargeLogitsStayFinite) {
  const GraspHeadOutput o = evaluate_head(800.0, -800.0, 0.0, ProbabilityHead::kUnnormalized);
  EXPECT_NEAR(o.p_success, 1.0, 1e-12);
  EXPECT_TRUE(std::isfinite(o.energy_failure));
  EXPECT_GT(o.energy_failure, 1000.0);
}

TEST(ProbabilityHead, PartialsMatchCentralDifferences) {
  const double h = 1e-6;
  for (ProbabilityHead head : {ProbabilityHead::kUnnormalized, ProbabilityHead::kNormalized}) {
    for (double a : {-2.0, 0.3, 3.0})
      for (double b : {-1.0, 0.5, 4.0}) {
        const double T = 0.3;
        const GraspHeadOutput o = evaluate_head(a, b, T, head);
        for (int k = 0; k < 2; ++k) {
          const GraspHeadOutput p = evaluate_head(a + (k == 0) * h, b + (k == 1) * h, T, head);
          const GraspHeadOutput m = evaluate_head(a - (k == 0) * h, b - (k == 1) * h, T, head);
          EXPECT_NEAR((p.energy_success - m.energy_success) / (2 * h), o.d_energy_success_d_a[k], 1e-7);
          EXPECT_NEAR((p.energy_failure - m.energy_failure) / (2 * h), o.d_energy_failure_d_a[k], 1e-7);
          EXPECT_NEAR((p.p_success - m.p_success) / (2 * h), o.d_p_success_d_a[k], 1e-8);
          EXPECT_NEAR((p.entropy - m.entropy) / (2 * h), o.d_entropy_d_a[k], 1e-7);
        }
        const GraspHeadOutput tp = evaluate_head(a, b, T + h, head), tm = evaluate_head(a, b, T - h, head);
        EXPECT_NEAR((tp.energy_success - tm.energy_success) / (2 * h), o.d_energy_success_d_log_temperature, 1e-7);
      }
  }
}

TEST(ProbabilityHead, GivenIdentityCalibrationThenOutputsAreBitwiseTheHeadsOwn) {
  for (ProbabilityHead head : {ProbabilityHead::kUnnormalized, ProbabilityHead::kNormalized}) {
    const GraspHeadOutput plain = evaluate_head(1.3, -0.4, 0.2, head), same = evaluate_head(1.3, -0.4, 0.2, head, {});
    EXPECT_EQ(plain.p_success, same.p_success);
    EXPECT_EQ(plain.entropy, same.entropy);
    EXPECT_EQ(plain.d_entropy_d_a[0], same.d_entropy_d_a[0]);
  }
}

TEST(ProbabilityHead, GivenACalibrationThenPSuccessIsTheMappedOneAndTheEnergiesStay) {
  ProbabilityCalibration cal;
  cal.scale = 0.7;
  cal.bias = -0.9;
  for (ProbabilityHead head : {ProbabilityHead::kUnnormalized, ProbabilityHead::kNormalized})
    for (double a : {-3.0, 0.2, 2.5, 12.0}) {
      const GraspHeadOutput raw = evaluate_head(a, 0.3, 0.1, head), c = evaluate_head(a, 0.3, 0.1, head, cal);
      const double logit = std::log(raw.p_success) - std::log1p(-raw.p_success);
      const double expected = 1.0 / (1.0 + std::exp(-(cal.scale * logit + cal.bias)));
      EXPECT_NEAR(c.p_success, expected, 1e-12 + 1e-9 * expected) << a;
      EXPECT_NEAR(c.entropy, binary_entropy(expected), 1e-9);
      EXPECT_EQ(c.energy_success, raw.energy_success);
      EXPECT_EQ(c.energy_failure, raw.energy_failure);
      EXPECT_EQ(c.p_failure, raw.p_failure);
    }
}

TEST(ProbabilityHead, GivenACalibrationThenItsPartialsMatchCentralDifferences) {
  ProbabilityCalibration cal;
  cal.scale = 0.55;
  cal.bias = -1.4;
  const double h = 1e-6;
  for (ProbabilityHead head : {ProbabilityHead::kUnnormalized, ProbabilityHead::kNormalized})
    for (double a : {-2.0, 0.3, 3.0, 9.0})
      for (double b : {-1.0, 0.5, 4.0}) {
        const GraspHeadOutput o = evaluate_head(a, b, 0.3, head, cal);
        for (int k = 0; k < 2; ++k) {
          const GraspHeadOutput p = evaluate_head(a + (k == 0) * h, b + (k == 1) * h, 0.3, head, cal);
          const GraspHeadOutput m = evaluate_head(a - (k == 0) * h, b - (k == 1) * h, 0.3, head, cal);
          EXPECT_NEAR((p.p_success - m.p_success) / (2 * h), o.d_p_success_d_a[k], 1e-8) << a << " " << b;
          EXPECT_NEAR((p.entropy - m.entropy) / (2 * h), o.d_entropy_d_a[k], 1e-7) << a << " " << b;
        }
      }
}

}  // namespace
}  // namespace agdds::inference
