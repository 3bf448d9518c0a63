#pragma once
// The calibrated energy-based grasp model (docs/method.md, grasp model; docs/grasp_model.md):
// logits (a_S, a_F) = f(g, scene points, sigma), with exact gradients with respect to the grasp
// pose, every scene point and every parameter.
//
// Architecture (all sizes in GraspEnergyArchitecture):
//   1. The 30 gripper query points x_i (agdds/grasp/gripper.hpp) are moved by g: q_i = R x_i + t.
//   2. At each q_i, for the target and the background points and each of 3 radii r (5, 10, 20 mm):
//      density = sum_j k_r(|q_i - p_j|^2), k_r(d2) = exp(-d2 / (2 r^2)) (1 - d2 / c_r^2)^2 for
//      d2 < c_r^2 (c_r = 1.5 r; the taper makes k_r smooth at the cutoff), squashed
//      with log1p. 30 x 2 x 3 = 180 features.
//   3. The approach axis R e_z (3 features), the TCP's offset from the target centre t / scale
//      (3 features, when pose_feature_scale_m > 0: the kernels see nothing beyond 30 mm, so
//      without it a grasp farther out has no gradient towards the target), and a noise embedding
//      of sigma (log sigma, sin/cos(2^k log sigma), k < noise_frequency_count).
//      With gravity_features, 2 more before the noise embedding: the closing axis's vertical
//      component squared ((R e_x).z^2: the hand is symmetric under a half turn about its approach)
//      and the target centre's height above the table (centre_world.z / kGravityHeightScaleM; the
//      world's table top is z = 0). Every other input is unchanged when the map is turned about
//      the vertical, and none of them says how the fingers sit against gravity.
//   4. MLP: input -> hidden -> hidden -> 2 logits, SiLU activations.
// Pose convention (the grasp tangent): g = centre_T_tcp (world_T_tcp with centre_world subtracted
// from the translation); a pose gradient is (dL/dt in metres (3), dL/d delta_rot (3)) for the
// perturbation R <- so3_exp(delta_rot) R, t <- t + delta_t, the step of grasp::apply_grasp_step
// (whose translation is in scaled units: divide dL/dt_m by the scale, grasp::to_scaled_tangent).
//
// Thread safety: a model is read-only during evaluation; each thread uses its own
// GraspEnergyWorkspace. Evaluation of one grasp does not allocate once the workspace has warmed.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "agdds/grasp/grasp_coordinates.hpp"
#include "agdds/inference/grasp_probability_head.hpp"
#include "agdds/inference/scene_point_index.hpp"
#include "agdds/inference/scene_points.hpp"

namespace agdds::splat {
class ThreadPool;
}

namespace agdds::inference {

using grasp::Pose;
using grasp::Vector6d;

/// Every size and setting of the model; the weights file stores all of them.
struct GraspEnergyArchitecture {
  int query_point_count = 30;            ///< must equal grasp::gripper_query_points_tcp().cols()
  double kernel_radius_m = 0.005;        ///< smallest kernel radius; the others double it each time
  int kernel_radius_count = 3;           ///< 5, 10, 20 mm
  double kernel_cutoff_factor = 1.5;     ///< kernel support radius = factor x radius (30 mm at 20 mm)
  int noise_frequency_count = 3;         ///< sin/cos pairs of the noise embedding
  int hidden_units = 128;                ///< both hidden layers
  ProbabilityHead head = ProbabilityHead::kUnnormalized;
  /// The TCP offset from the target centre enters as t / this (3 inputs); 0: not an input (the
  /// models trained before it; their files have no such field).
  double pose_feature_scale_m = 0.1;
  /// The closing axis's tilt and the target's height above the table as 2 inputs; false in the
  /// files made before it (no such field).
  bool gravity_features = false;
  static constexpr double kGravityHeightScaleM = 0.1;

  bool has_pose_features() const { return pose_feature_scale_m > 0.0; }
  int density_feature_count() const { return query_point_count * 2 * kernel_radius_count; }
  /// Where the gravity inputs start (after densities, approach, offset).
  int gravity_input_offset() const { return density_feature_count() + 3 + (has_pose_features() ? 3 : 0); }
  /// Where the noise embedding starts in the input (after the gravity inputs, when on).
  int noise_input_offset() const { return gravity_input_offset() + (gravity_features ? 2 : 0); }
  int input_size() const { return noise_input_offset() + 1 + 2 * noise_frequency_count; }
  int parameter_count() const;
  double largest_cutoff_m() const;
  /// Throws std::invalid_argument naming the first setting out of range.
  void validate() const;
  /// Names the first setting that differs from `other` ("hidden_units: 64 vs 128"), "" when equal.
  std::string first_difference(const GraspEnergyArchitecture& other) const;
};

/// The two logits of one grasp.
struct GraspLogits {
  double a_success = 0.0, a_failure = 0.0;
};

/// Scratch of one thread: activations of the last forward, kept for its backward.
class GraspEnergyWorkspace {
 public:
  explicit GraspEnergyWorkspace(const GraspEnergyArchitecture& architecture);
  /// (query point, scene point) pairs inside the largest cutoff in the last forward (cost measure).
  int pair_count() const { return static_cast<int>(pairs.size()); }

 private:
  friend class GraspEnergyModel;
  struct Pair {  // one (query point, scene point) inside the largest cutoff
    int query, column;
    PointSet set;
    Eigen::Vector3d offset;  // q - p
    double d2;
    double largest_gauss;  // exp(-d2 / (2 r^2)) of the largest radius
  };
  std::vector<Pair> pairs;
  Eigen::Matrix3Xd query_points;  // q_i of the last forward
  Eigen::Vector3d approach, closing;
  Eigen::VectorXd densities;      // raw sums, per (query, set, radius) as the feature order
  Eigen::VectorXd input, z1, s1, h1, z2, s2, h2;  // s = sigmoid(z), h = z s
  Eigen::VectorXd d_input, d_z1, d_h1, d_z2;
};

/// Where backward adds its gradients; a null pointer skips that part (and its cost).
struct LogitGradientSinks {
  Vector6d* pose = nullptr;                 ///< grasp tangent (dL/dt_m, dL/d delta_rot); added to
  Eigen::Matrix3Xd* target_points = nullptr;      ///< 3 x N_target, added to
  Eigen::Matrix3Xd* background_points = nullptr;  ///< 3 x N_background, added to
  Eigen::VectorXd* parameters = nullptr;    ///< parameter_count(), added to
};

class GraspEnergyModel {
 public:
  /// Deterministic initialisation from `seed`: weights uniform in +-1/sqrt(fan_in) (biases too),
  /// log-temperature 0. Precondition: a valid architecture (std::invalid_argument).
  GraspEnergyModel(const GraspEnergyArchitecture& architecture, std::uint64_t seed);
  /// A model with the given parameters. Precondition: parameters.size() == parameter_count().
  GraspEnergyModel(const GraspEnergyArchitecture& architecture, Eigen::VectorXd parameters);

  const GraspEnergyArchitecture& architecture() const { return architecture_; }
  /// All parameters in one vector: W1 (hidden x input, column-major), b1, W2, b2, W3 (2 x hidden),
  /// b3, log-temperature T (last).
  const Eigen::VectorXd& parameters() const { return parameters_; }
  Eigen::VectorXd& mutable_parameters() { return parameters_; }
  int parameter_count() const { return static_cast<int>(parameters_.size()); }
  double log_temperature() const { return parameters_(parameters_.size() - 1); }

  /// The index the model's densities need (cells = the largest kernel cutoff).
  ScenePointIndex make_index(const ScenePoints& points) const;

  /// Logits of grasp centre_T_tcp at noise level sigma > 0 (not checked here: see evaluate_batch).
  /// Keeps the activations in `workspace` for backward.
  GraspLogits forward(const ScenePointIndex& index, const Pose& centre_T_tcp, double sigma,
                      GraspEnergyWorkspace& workspace) const;

  /// Gradients of L = u_success a_S + u_failure a_F at the grasp of the last forward on
  /// `workspace` (same index and pose), added to the non-null sinks.
  void backward(const ScenePointIndex& index, const Pose& centre_T_tcp, double u_success, double u_failure,
                GraspEnergyWorkspace& workspace, const LogitGradientSinks& sinks) const;

  /// The log-temperature's place in parameters().
  int log_temperature_index() const { return parameter_count() - 1; }

  /// The readout of p_S fitted after training (identity unless set; not a parameter).
  const ProbabilityCalibration& calibration() const { return calibration_; }
  /// Throws std::invalid_argument when calibration.problem() is not empty.
  void set_calibration(const ProbabilityCalibration& calibration);

 private:
  GraspEnergyArchitecture architecture_;
  Eigen::VectorXd parameters_;
  ProbabilityCalibration calibration_;
  Eigen::Matrix3Xd query_points_tcp_;
};

/// One grasp evaluated: logits, the head, and (when asked) the pose gradient of E_S.
struct GraspEvaluation {
  GraspLogits logits;
  GraspHeadOutput head;
  Vector6d d_energy_success_d_pose = Vector6d::Zero();  ///< grasp tangent in metres, see above
};

/// Logits, head and optionally dE_S/dpose of one grasp.
GraspEvaluation evaluate_grasp(const GraspEnergyModel& model, const ScenePointIndex& index, const Pose& centre_T_tcp,
                               double sigma, bool with_pose_gradient, GraspEnergyWorkspace& workspace);

/// Every grasp of `centre_T_tcp` evaluated on `pool`, one task per grasp: bitwise the same results
/// for any thread count. Preconditions (std::invalid_argument): sigma > 0 and finite; every pose
/// finite with an orthonormal rotation.
std::vector<GraspEvaluation> evaluate_batch(const GraspEnergyModel& model, const ScenePointIndex& index,
                                            const std::vector<Pose>& centre_T_tcp, double sigma,
                                            bool with_pose_gradient, splat::ThreadPool& pool);

}  // namespace agdds::inference
