// The backward of the grasp energy model is the exact derivative of its forward: the gradients of
// both logits (and of E_S) with respect to the pose (grasp tangent), every scene point and every
// parameter match central finite differences.

#include <gtest/gtest.h>

#include <cmath>

#include "agdds/inference/grasp_energy_model.hpp"
#include "inference_test_scenes.hpp"

namespace agdds::inference {
namespace {

constexpr double kSigma = 0.1;

GraspEnergyArchitecture small_architecture() {
  GraspEnergyArchitecture a;
  a.hidden_units = 24;
  return a;
}

GraspLogits logits_at(const GraspEnergyModel& m, const ScenePoints& s, const Pose& g) {
  GraspEnergyWorkspace ws(m.architecture());
  return m.forward(m.make_index(s), g, kSigma, ws);
}

// Relative agreement of an analytic derivative with a central difference.
void expect_close(double analytic, double numeric, double scale, const std::string& what) {
  EXPECT_NEAR(analytic, numeric, 1e-6 * std::max(scale, 1e-3)) << what;
}

// dE_S/dpose of grasp g (from evaluate_grasp) against central differences of E_S along the grasp tangent.
void expect_success_energy_pose_gradient_matches(const GraspEnergyModel& m, const ScenePointIndex& index, const Pose& g,
                                                 GraspEnergyWorkspace& ws, const std::string& what) {
  const Vector6d grad = evaluate_grasp(m, index, g, kSigma, true, ws).d_energy_success_d_pose;
  const double h = 1e-6;
  for (int k = 0; k < 6; ++k) {
    Vector6d d = Vector6d::Zero();
    d(k) = h;
    const double ep = evaluate_grasp(m, index, grasp::apply_grasp_step(g, d, 1.0), kSigma, false, ws).head.energy_success;
    const double en = evaluate_grasp(m, index, grasp::apply_grasp_step(g, -d, 1.0), kSigma, false, ws).head.energy_success;
    expect_close(grad(k), (ep - en) / (2 * h), grad.norm(), what + " pose " + std::to_string(k));
  }
}

TEST(GraspEnergyGradients, GivenGraspsTouchingTheTargetThenEveryKernelSeesPoints) {
  const GraspEnergyModel m(GraspEnergyArchitecture{}, 1);
  const ScenePoints s = test::synthetic_scene(128, 128);
  const ScenePointIndex index = m.make_index(s);
  GraspEnergyWorkspace ws(m.architecture());
  const GraspEvaluation e = evaluate_grasp(m, index, test::grasps_near_target(1).front(), kSigma, true, ws);
  EXPECT_TRUE(std::isfinite(e.head.energy_success));
  EXPECT_GT(e.d_energy_success_d_pose.norm(), 0.0);
}

TEST(GraspEnergyGradients, PoseGradientOfBothLogitsMatchesCentralDifferences) {
  const GraspEnergyModel m(small_architecture(), 2);
  const ScenePoints s = test::synthetic_scene(128, 128);
  const ScenePointIndex index = m.make_index(s);
  GraspEnergyWorkspace ws(m.architecture());
  const double h = 1e-6;
  for (const Pose& g : test::grasps_near_target(5)) {
    for (int which = 0; which < 2; ++which) {
      Vector6d grad = Vector6d::Zero();
      LogitGradientSinks sinks;
      sinks.pose = &grad;
      m.forward(index, g, kSigma, ws);
      m.backward(index, g, which == 0, which == 1, ws, sinks);
      for (int k = 0; k < 6; ++k) {
        Vector6d d = Vector6d::Zero();
        d(k) = h;
        // apply_grasp_step with scale 1: the tangent in metres.
        const GraspLogits p = m.forward(index, grasp::apply_grasp_step(g, d, 1.0), kSigma, ws);
        const GraspLogits n = m.forward(index, grasp::apply_grasp_step(g, -d, 1.0), kSigma, ws);
        const double fd = which == 0 ? (p.a_success - n.a_success) / (2 * h) : (p.a_failure - n.a_failure) / (2 * h);
        expect_close(grad(k), fd, grad.norm(), "logit " + std::to_string(which) + " pose " + std::to_string(k));
      }
    }
  }
}

TEST(GraspEnergyGradients, GivenAGraspFarFromEveryPointThenOnlyThePoseFeaturesGiveItAGradient) {
  const ScenePoints s = test::synthetic_scene(128, 128);
  Pose g = test::grasps_near_target(1).front();
  g.translation() += Eigen::Vector3d(0.15, -0.1, 0.2);  // beyond every kernel's 30 mm
  for (double scale : {0.0, 0.1}) {
    GraspEnergyArchitecture a = small_architecture();
    a.pose_feature_scale_m = scale;
    const GraspEnergyModel m(a, 7);
    const ScenePointIndex index = m.make_index(s);
    GraspEnergyWorkspace ws(a);
    const GraspEvaluation e = evaluate_grasp(m, index, g, kSigma, true, ws);
    ASSERT_EQ(ws.pair_count(), 0);
    const Eigen::Vector3d d_t = e.d_energy_success_d_pose.head<3>();
    if (scale == 0.0) {
      EXPECT_EQ(d_t.norm(), 0.0) << "without pose features nothing pulls it back";
      continue;
    }
    ASSERT_GT(d_t.norm(), 0.0);
    expect_success_energy_pose_gradient_matches(m, index, g, ws, "far grasp");
  }
}

TEST(GraspEnergyGradients, PoseGradientOfTheSuccessEnergyMatchesCentralDifferences) {
  for (ProbabilityHead head : {ProbabilityHead::kUnnormalized, ProbabilityHead::kNormalized}) {
    GraspEnergyArchitecture a = small_architecture();
    a.head = head;
    GraspEnergyModel m(a, 3);
    m.mutable_parameters()(m.log_temperature_index()) = 0.4;
    const ScenePoints s = test::synthetic_scene(128, 128);
    const ScenePointIndex index = m.make_index(s);
    GraspEnergyWorkspace ws(a);
    for (const Pose& g : test::grasps_near_target(3, 9))
      expect_success_energy_pose_gradient_matches(m, index, g, ws, to_string(head));
  }
}

TEST(GraspEnergyGradients, PoseGradientsOfTheFailureEnergyAndOfPSuccessMatchCentralDifferences) {
  GraspEnergyModel m(small_architecture(), 6);
  m.mutable_parameters()(m.log_temperature_index()) = -0.3;
  const ScenePoints s = test::synthetic_scene(128, 128);
  const ScenePointIndex index = m.make_index(s);
  GraspEnergyWorkspace ws(m.architecture());
  const double h = 1e-6;
  for (const Pose& g : test::grasps_near_target(3, 10)) {
    const GraspEvaluation e = evaluate_grasp(m, index, g, kSigma, false, ws);
    Vector6d d_energy_failure = Vector6d::Zero(), d_p_success = Vector6d::Zero();
    LogitGradientSinks sinks;
    sinks.pose = &d_energy_failure;
    m.backward(index, g, e.head.d_energy_failure_d_a[0], e.head.d_energy_failure_d_a[1], ws, sinks);
    sinks.pose = &d_p_success;
    m.backward(index, g, e.head.d_p_success_d_a[0], e.head.d_p_success_d_a[1], ws, sinks);
    for (int k = 0; k < 6; ++k) {
      Vector6d d = Vector6d::Zero();
      d(k) = h;
      const GraspHeadOutput p = evaluate_grasp(m, index, grasp::apply_grasp_step(g, d, 1.0), kSigma, false, ws).head;
      const GraspHeadOutput n = evaluate_grasp(m, index, grasp::apply_grasp_step(g, -d, 1.0), kSigma, false, ws).head;
      expect_close(d_energy_failure(k), (p.energy_failure - n.energy_failure) / (2 * h), d_energy_failure.norm(), "E_F");
      expect_close(d_p_success(k), (p.p_success - n.p_success) / (2 * h), d_p_success.norm(), "p_S");
    }
  }
}

TEST(GraspEnergyGradients, WithGravityFeaturesThePoseGradientsStillMatchCentralDifferences) {
  GraspEnergyArchitecture a = small_architecture();
  a.gravity_features = true;
  GraspEnergyModel m(a, 8);
  m.mutable_parameters()(m.log_temperature_index()) = 0.2;
  ScenePoints s = test::synthetic_scene(128, 128);
  s.centre_world = Eigen::Vector3d(0.5, 0.05, 0.04);
  const ScenePointIndex index = m.make_index(s);
  GraspEnergyWorkspace ws(a);
  // Tilted grasps (closing axis well off horizontal), near the target and beyond every kernel.
  for (Pose g : test::grasps_near_target(3, 11)) {
    g.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(0.3, 1.0, 0.2).normalized()).toRotationMatrix() * g.linear();
    ASSERT_GT(std::abs(g.linear()(2, 0)), 0.05);
    expect_success_energy_pose_gradient_matches(m, index, g, ws, "gravity, near");
    g.translation() += Eigen::Vector3d(0.2, 0.1, 0.15);
    expect_success_energy_pose_gradient_matches(m, index, g, ws, "gravity, far");
  }
}

TEST(GraspEnergyGradients, OnlyGravityFeaturesTellTheClosingAxisTiltAndTheTargetHeight) {
  // A grasp far from every point with a horizontal approach: turning it about its approach axis
  // tilts the closing axis and changes nothing else the model sees; lifting the whole scene
  // changes only centre_world.z.
  ScenePoints s = test::synthetic_scene(64, 64);
  s.centre_world = Eigen::Vector3d(0.5, 0.0, 0.03);
  ScenePoints lifted = s;
  lifted.centre_world.z() += 0.05;
  Pose level = Pose::Identity();
  level.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();  // approach along +x
  level.translation() = Eigen::Vector3d(0.0, 0.3, 0.1);
  ASSERT_NEAR(level.linear().col(0).z(), -1.0, 1e-12);  // closing axis vertical
  Pose turned = level;
  turned.linear() = Eigen::AngleAxisd(M_PI / 2, level.linear().col(2)).toRotationMatrix() * level.linear();
  ASSERT_NEAR(turned.linear().col(0).z(), 0.0, 1e-12);
  for (bool gravity : {false, true}) {
    GraspEnergyArchitecture a = small_architecture();
    a.gravity_features = gravity;
    const GraspEnergyModel m(a, 9);
    const GraspLogits base = logits_at(m, s, level), t = logits_at(m, s, turned), up = logits_at(m, lifted, level);
    if (gravity) {
      EXPECT_NE(base.a_success, t.a_success);
      EXPECT_NE(base.a_success, up.a_success);
    } else {
      EXPECT_EQ(base.a_success, t.a_success);
      EXPECT_EQ(base.a_success, up.a_success);
    }
  }
}

TEST(GraspEnergyGradients, PointGradientsMatchCentralDifferences) {
  const GraspEnergyModel m(small_architecture(), 4);
  const ScenePoints s = test::synthetic_scene(64, 64);
  const Pose g = test::grasps_near_target(1, 5).front();
  Eigen::Matrix3Xd d_target = Eigen::Matrix3Xd::Zero(3, 64), d_background = Eigen::Matrix3Xd::Zero(3, 64);
  {
    const ScenePointIndex index = m.make_index(s);
    GraspEnergyWorkspace ws(m.architecture());
    LogitGradientSinks sinks;
    sinks.target_points = &d_target;
    sinks.background_points = &d_background;
    m.forward(index, g, kSigma, ws);
    m.backward(index, g, 0.7, -1.3, ws, sinks);  // L = 0.7 a_S - 1.3 a_F
  }
  ASSERT_GT(d_target.norm(), 0.0);
  ASSERT_GT(d_background.norm(), 0.0);
  const double h = 1e-7;
  const double scale = std::max(d_target.cwiseAbs().maxCoeff(), d_background.cwiseAbs().maxCoeff());
  int checked_nonzero = 0;
  for (int set = 0; set < 2; ++set)
    for (int j = 0; j < 64; ++j)
      for (int c = 0; c < 3; ++c) {
        ScenePoints p = s, n = s;
        (set == 0 ? p.target : p.background)(c, j) += h;
        (set == 0 ? n.target : n.background)(c, j) -= h;
        const GraspLogits lp = logits_at(m, p, g), ln = logits_at(m, n, g);
        const double fd = (0.7 * (lp.a_success - ln.a_success) - 1.3 * (lp.a_failure - ln.a_failure)) / (2 * h);
        const double analytic = (set == 0 ? d_target : d_background)(c, j);
        expect_close(analytic, fd, scale, (set == 0 ? "target " : "background ") + std::to_string(j));
        checked_nonzero += analytic != 0.0;
      }
  EXPECT_GT(checked_nonzero, 20);
}

TEST(GraspEnergyGradients, ParameterGradientsMatchCentralDifferences) {
  const GraspEnergyModel base(small_architecture(), 5);
  const ScenePoints s = test::synthetic_scene(128, 128);
  const ScenePointIndex index = base.make_index(s);
  const Pose g = test::grasps_near_target(1, 6).front();
  GraspEnergyWorkspace ws(base.architecture());
  Eigen::VectorXd grad = Eigen::VectorXd::Zero(base.parameter_count());
  LogitGradientSinks sinks;
  sinks.parameters = &grad;
  base.forward(index, g, kSigma, ws);
  base.backward(index, g, -0.4, 0.9, ws, sinks);
  // Every parameter of the last two layers and a spread sample of the first.
  std::vector<int> which;
  for (int i = 0; i < base.parameter_count(); i += (i < base.parameter_count() - 2 * 24 * 24 - 200 ? 37 : 1)) which.push_back(i);
  const double h = 1e-6;
  GraspEnergyModel m = base;
  for (int i : which) {
    const double keep = m.parameters()(i);
    m.mutable_parameters()(i) = keep + h;
    const GraspLogits p = m.forward(index, g, kSigma, ws);
    m.mutable_parameters()(i) = keep - h;
    const GraspLogits n = m.forward(index, g, kSigma, ws);
    m.mutable_parameters()(i) = keep;
    const double fd = (-0.4 * (p.a_success - n.a_success) + 0.9 * (p.a_failure - n.a_failure)) / (2 * h);
    expect_close(grad(i), fd, grad.cwiseAbs().maxCoeff(), "parameter " + std::to_string(i));
  }
  EXPECT_EQ(grad(base.log_temperature_index()), 0.0);  // logits do not depend on T
  EXPECT_GT(which.size(), 1000u);
}

}  // namespace
}  // namespace agdds::inference
