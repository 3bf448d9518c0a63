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

}  // namespace
}  // namespace agdds::inference
