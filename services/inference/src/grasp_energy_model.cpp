#include "agdds/inference/grasp_energy_model.hpp"

#include <cmath>
#include <random>
#include <sstream>
#include <stdexcept>

#include "agdds/grasp/gripper.hpp"
#include "agdds/splat/thread_pool.hpp"
#include "pose_check.hpp"

namespace agdds::inference {
namespace {

double sigmoid(double x) { return x >= 0 ? 1.0 / (1.0 + std::exp(-x)) : std::exp(x) / (1.0 + std::exp(x)); }

// Offsets of the parameter blocks in the flat vector.
struct Layout {
  int D, H;
  int w1() const { return 0; }
  int b1() const { return H * D; }
  int w2() const { return b1() + H; }
  int b2() const { return w2() + H * H; }
  int w3() const { return b2() + H; }
  int b3() const { return w3() + 2 * H; }
  int log_temperature() const { return b3() + 2; }
  int count() const { return log_temperature() + 1; }
};
Layout layout_of(const GraspEnergyArchitecture& a) { return {a.input_size(), a.hidden_units}; }

}  // namespace

int GraspEnergyArchitecture::parameter_count() const { return layout_of(*this).count(); }

double GraspEnergyArchitecture::largest_cutoff_m() const {
  return kernel_cutoff_factor * kernel_radius_m * std::ldexp(1.0, kernel_radius_count - 1);
}

void GraspEnergyArchitecture::validate() const {
  auto fail = [](const std::string& why) { throw std::invalid_argument("GraspEnergyArchitecture: " + why); };
  const int gripper_points = static_cast<int>(grasp::gripper_query_points_tcp().cols());
  if (query_point_count != gripper_points)
    fail("query_point_count is " + std::to_string(query_point_count) + ", the gripper has " +
         std::to_string(gripper_points) + " query points");
  if (!(kernel_radius_m > 0.0) || !std::isfinite(kernel_radius_m)) fail("kernel_radius_m must be finite and > 0");
  if (kernel_radius_count < 1 || kernel_radius_count > 6) fail("kernel_radius_count must be in 1..6");
  if (!(kernel_cutoff_factor >= 1.0) || !std::isfinite(kernel_cutoff_factor)) fail("kernel_cutoff_factor must be >= 1");
  if (noise_frequency_count < 0 || noise_frequency_count > 16) fail("noise_frequency_count must be in 0..16");
  if (hidden_units < 1 || hidden_units > 4096) fail("hidden_units must be in 1..4096");
  if (head != ProbabilityHead::kUnnormalized && head != ProbabilityHead::kNormalized) fail("unknown head");
  if (!(pose_feature_scale_m >= 0.0) || !std::isfinite(pose_feature_scale_m)) fail("pose_feature_scale_m must be finite and >= 0");
}

std::string GraspEnergyArchitecture::first_difference(const GraspEnergyArchitecture& o) const {
  std::ostringstream s;
  s.precision(17);
  if (query_point_count != o.query_point_count) s << "query_point_count: " << query_point_count << " vs " << o.query_point_count;
  else if (kernel_radius_m != o.kernel_radius_m) s << "kernel_radius_m: " << kernel_radius_m << " vs " << o.kernel_radius_m;
  else if (kernel_radius_count != o.kernel_radius_count) s << "kernel_radius_count: " << kernel_radius_count << " vs " << o.kernel_radius_count;
  else if (kernel_cutoff_factor != o.kernel_cutoff_factor) s << "kernel_cutoff_factor: " << kernel_cutoff_factor << " vs " << o.kernel_cutoff_factor;
  else if (noise_frequency_count != o.noise_frequency_count) s << "noise_frequency_count: " << noise_frequency_count << " vs " << o.noise_frequency_count;
  else if (hidden_units != o.hidden_units) s << "hidden_units: " << hidden_units << " vs " << o.hidden_units;
  else if (head != o.head) s << "head: " << to_string(head) << " vs " << to_string(o.head);
  else if (pose_feature_scale_m != o.pose_feature_scale_m) s << "pose_feature_scale_m: " << pose_feature_scale_m << " vs " << o.pose_feature_scale_m;
  else if (gravity_features != o.gravity_features) s << "gravity_features: " << gravity_features << " vs " << o.gravity_features;
  return s.str();
}

GraspEnergyWorkspace::GraspEnergyWorkspace(const GraspEnergyArchitecture& a) {
  const int Q = a.query_point_count, H = a.hidden_units, D = a.input_size();
  pairs.reserve(8192);
  query_points.resize(3, Q);
  densities.resize(Q * 2 * a.kernel_radius_count);
  input.resize(D);
  d_input.resize(D);
  for (Eigen::VectorXd* v : {&z1, &s1, &h1, &z2, &s2, &h2, &d_z1, &d_h1, &d_z2}) v->resize(H);
}

GraspEnergyModel::GraspEnergyModel(const GraspEnergyArchitecture& architecture, std::uint64_t seed)
    : architecture_(architecture) {
  architecture_.validate();
  query_points_tcp_ = grasp::gripper_query_points_tcp();
  const Layout L = layout_of(architecture_);
  parameters_ = Eigen::VectorXd::Zero(L.count());
  std::mt19937_64 rng(seed);
  auto uniform = [&](double bound) {  // from the raw bits: the same numbers on every library
    return bound * (2.0 * (static_cast<double>(rng() >> 11) * (1.0 / 9007199254740992.0)) - 1.0);
  };
  auto fill = [&](int offset, int count, int fan_in) {
    const double bound = 1.0 / std::sqrt(static_cast<double>(fan_in));
    for (int i = 0; i < count; ++i) parameters_(offset + i) = uniform(bound);
  };
  fill(L.w1(), L.H * L.D, L.D);
  fill(L.b1(), L.H, L.D);
  fill(L.w2(), L.H * L.H, L.H);
  fill(L.b2(), L.H, L.H);
  fill(L.w3(), 2 * L.H, L.H);
  fill(L.b3(), 2, L.H);
  parameters_(L.log_temperature()) = 0.0;
}

GraspEnergyModel::GraspEnergyModel(const GraspEnergyArchitecture& architecture, Eigen::VectorXd parameters)
    : architecture_(architecture), parameters_(std::move(parameters)) {
  architecture_.validate();
  query_points_tcp_ = grasp::gripper_query_points_tcp();
  if (parameters_.size() != architecture_.parameter_count())
    throw std::invalid_argument("GraspEnergyModel: " + std::to_string(parameters_.size()) + " parameters given, the architecture has " +
                                std::to_string(architecture_.parameter_count()));
}

void GraspEnergyModel::set_calibration(const ProbabilityCalibration& calibration) {
  if (const std::string why = calibration.problem(); !why.empty()) throw std::invalid_argument("GraspEnergyModel: " + why);
  calibration_ = calibration;
}

ScenePointIndex GraspEnergyModel::make_index(const ScenePoints& points) const {
  return ScenePointIndex(points, 0.5 * architecture_.largest_cutoff_m());
}

GraspLogits GraspEnergyModel::forward(const ScenePointIndex& index, const Pose& g, double sigma,
                                      GraspEnergyWorkspace& ws) const {
  const GraspEnergyArchitecture& a = architecture_;
  const Layout L = layout_of(a);
  const int Q = a.query_point_count, R = a.kernel_radius_count;
  const double largest_r = a.kernel_radius_m * std::ldexp(1.0, R - 1);
  const double largest_c2 = std::pow(a.kernel_cutoff_factor * largest_r, 2);
  const double inv_two_r2 = 1.0 / (2.0 * largest_r * largest_r);

  ws.query_points.noalias() = g.linear() * query_points_tcp_;
  ws.query_points.colwise() += g.translation();
  ws.approach = g.linear().col(2);
  ws.closing = g.linear().col(0);
  ws.densities.setZero();
  ws.pairs.clear();
  for (int i = 0; i < Q; ++i) {
    const Eigen::Vector3d q = ws.query_points.col(i);
    for (int s = 0; s < 2; ++s) {
      const PointSet set = static_cast<PointSet>(s);
      double* density = ws.densities.data() + (i * 2 + s) * R;
      index.for_each_near(set, q, largest_c2, [&](int column, const Eigen::Vector3d& p, double d2) {
        // exp(-d2 / (2 r^2)) for r = largest / 2^m is the largest radius' value to the power 4^m.
        double gauss = std::exp(-d2 * inv_two_r2);
        ws.pairs.push_back({i, column, set, q - p, d2, gauss});
        double c2 = largest_c2;
        for (int m = R - 1; m >= 0; --m) {
          const double u = d2 / c2;
          if (u < 1.0) density[m] += gauss * (1.0 - u) * (1.0 - u);
          gauss *= gauss;
          gauss *= gauss;
          c2 *= 0.25;
        }
      });
    }
  }
  const int F = a.density_feature_count(), N = a.noise_input_offset();
  for (int f = 0; f < F; ++f) ws.input(f) = std::log1p(ws.densities(f));
  ws.input.segment<3>(F) = ws.approach;
  if (a.has_pose_features()) ws.input.segment<3>(F + 3) = g.translation() / a.pose_feature_scale_m;
  if (a.gravity_features) {
    const int G = a.gravity_input_offset();
    ws.input(G) = ws.closing.z() * ws.closing.z();
    ws.input(G + 1) = index.centre_world().z() / GraspEnergyArchitecture::kGravityHeightScaleM;
  }
  const double log_sigma = std::log(sigma);
  ws.input(N) = log_sigma;
  for (int k = 0; k < a.noise_frequency_count; ++k) {
    const double w = std::ldexp(1.0, k) * log_sigma;
    ws.input(N + 1 + 2 * k) = std::sin(w);
    ws.input(N + 2 + 2 * k) = std::cos(w);
  }

  const double* P = parameters_.data();
  const Eigen::Map<const Eigen::MatrixXd> W1(P + L.w1(), L.H, L.D), W2(P + L.w2(), L.H, L.H), W3(P + L.w3(), 2, L.H);
  const Eigen::Map<const Eigen::VectorXd> b1(P + L.b1(), L.H), b2(P + L.b2(), L.H), b3(P + L.b3(), 2);
  ws.z1.noalias() = W1 * ws.input;
  ws.z1 += b1;
  for (int k = 0; k < L.H; ++k) {
    ws.s1(k) = sigmoid(ws.z1(k));
    ws.h1(k) = ws.z1(k) * ws.s1(k);
  }
  ws.z2.noalias() = W2 * ws.h1;
  ws.z2 += b2;
  for (int k = 0; k < L.H; ++k) {
    ws.s2(k) = sigmoid(ws.z2(k));
    ws.h2(k) = ws.z2(k) * ws.s2(k);
  }
  const Eigen::Vector2d out = W3 * ws.h2 + b3;
  return {out(0), out(1)};
}

void GraspEnergyModel::backward(const ScenePointIndex& index, const Pose& g, double u_s, double u_f,
                                GraspEnergyWorkspace& ws, const LogitGradientSinks& sinks) const {
  const GraspEnergyArchitecture& a = architecture_;
  const Layout L = layout_of(a);
  const int Q = a.query_point_count, R = a.kernel_radius_count, F = a.density_feature_count();
  const double* P = parameters_.data();
  const Eigen::Map<const Eigen::MatrixXd> W1(P + L.w1(), L.H, L.D), W2(P + L.w2(), L.H, L.H), W3(P + L.w3(), 2, L.H);
  const Eigen::Vector2d d_out(u_s, u_f);

  // MLP, last layer first. silu'(z) = s (1 + z (1 - s)), s = sigmoid(z).
  ws.d_z2.noalias() = W3.transpose() * d_out;
  for (int k = 0; k < L.H; ++k) {
    const double s = ws.s2(k);
    ws.d_z2(k) *= s * (1.0 + ws.z2(k) * (1.0 - s));
  }
  ws.d_h1.noalias() = W2.transpose() * ws.d_z2;
  for (int k = 0; k < L.H; ++k) {
    const double s = ws.s1(k);
    ws.d_z1(k) = ws.d_h1(k) * s * (1.0 + ws.z1(k) * (1.0 - s));
  }
  if (sinks.parameters) {
    double* G = sinks.parameters->data();
    Eigen::Map<Eigen::MatrixXd>(G + L.w3(), 2, L.H).noalias() += d_out * ws.h2.transpose();
    Eigen::Map<Eigen::VectorXd>(G + L.b3(), 2) += d_out;
    Eigen::Map<Eigen::MatrixXd>(G + L.w2(), L.H, L.H).noalias() += ws.d_z2 * ws.h1.transpose();
    Eigen::Map<Eigen::VectorXd>(G + L.b2(), L.H) += ws.d_z2;
    Eigen::Map<Eigen::MatrixXd>(G + L.w1(), L.H, L.D).noalias() += ws.d_z1 * ws.input.transpose();
    Eigen::Map<Eigen::VectorXd>(G + L.b1(), L.H) += ws.d_z1;
  }
  if (!sinks.pose && !sinks.target_points && !sinks.background_points) return;
  ws.d_input.noalias() = W1.transpose() * ws.d_z1;

  // Features -> densities -> pairs -> query points and scene points.
  for (int f = 0; f < F; ++f) ws.d_input(f) /= 1.0 + ws.densities(f);  // d log1p(x) = dx / (1 + x)
  const double largest_r = a.kernel_radius_m * std::ldexp(1.0, R - 1);
  const double largest_c2 = std::pow(a.kernel_cutoff_factor * largest_r, 2);
  Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, 64> d_query = Eigen::Matrix3Xd::Zero(3, Q);
  for (const auto& pr : ws.pairs) {
    const double* d_density = ws.d_input.data() + (pr.query * 2 + static_cast<int>(pr.set)) * R;
    double r2 = largest_r * largest_r, c2 = largest_c2;
    double gauss = pr.largest_gauss;
    double d_d2 = 0.0;
    for (int m = R - 1; m >= 0; --m) {
      const double u = pr.d2 / c2;
      if (u < 1.0) {
        const double taper = (1.0 - u) * (1.0 - u);
        d_d2 += d_density[m] * gauss * (-taper / (2.0 * r2) - 2.0 * (1.0 - u) / c2);
      }
      gauss *= gauss;
      gauss *= gauss;
      c2 *= 0.25;
      r2 *= 0.25;
    }
    const Eigen::Vector3d d_q = 2.0 * d_d2 * pr.offset;
    d_query.col(pr.query) += d_q;
    Eigen::Matrix3Xd* sink = pr.set == PointSet::kTarget ? sinks.target_points : sinks.background_points;
    if (sink) sink->col(pr.column) -= d_q;
  }
  if (sinks.pose) {
    Eigen::Vector3d d_t = Eigen::Vector3d::Zero(), d_rot = Eigen::Vector3d::Zero();
    for (int i = 0; i < Q; ++i) {
      d_t += d_query.col(i);
      d_rot += (ws.query_points.col(i) - g.translation()).cross(d_query.col(i));
    }
    d_rot += ws.approach.cross(ws.d_input.segment<3>(F));
    // d(R e_x) = delta_rot x (R e_x) under the left perturbation; the height does not move with g.
    if (a.gravity_features)
      d_rot += ws.closing.cross(Eigen::Vector3d(0.0, 0.0, 2.0 * ws.closing.z() * ws.d_input(a.gravity_input_offset())));
    if (a.has_pose_features()) d_t += ws.d_input.segment<3>(F + 3) / a.pose_feature_scale_m;
    sinks.pose->head<3>() += d_t;
    sinks.pose->tail<3>() += d_rot;
  }
}

GraspEvaluation evaluate_grasp(const GraspEnergyModel& model, const ScenePointIndex& index, const Pose& g,
                               double sigma, bool with_pose_gradient, GraspEnergyWorkspace& ws) {
  GraspEvaluation e;
  e.logits = model.forward(index, g, sigma, ws);
  e.head = evaluate_head(e.logits.a_success, e.logits.a_failure, model.log_temperature(), model.architecture().head,
                         model.calibration());
  if (with_pose_gradient) {
    LogitGradientSinks sinks;
    sinks.pose = &e.d_energy_success_d_pose;
    model.backward(index, g, e.head.d_energy_success_d_a[0], e.head.d_energy_success_d_a[1], ws, sinks);
  }
  return e;
}

void check_grasp_pose(const Pose& g, const char* who) {
  const Eigen::Matrix3d R = g.linear();
  if (!g.matrix().allFinite() || (R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-6 || R.determinant() < 0)
    throw std::invalid_argument(std::string(who) + ": a grasp pose is not finite or not a rotation");
}

std::vector<GraspEvaluation> evaluate_batch(const GraspEnergyModel& model, const ScenePointIndex& index,
                                            const std::vector<Pose>& poses, double sigma, bool with_pose_gradient,
                                            splat::ThreadPool& pool) {
  if (!(sigma > 0.0) || !std::isfinite(sigma)) throw std::invalid_argument("evaluate_batch: sigma must be finite and > 0");
  for (const Pose& g : poses) check_grasp_pose(g, "evaluate_batch");
  std::vector<GraspEvaluation> out(poses.size());
  std::vector<GraspEnergyWorkspace> workspaces(pool.thread_count(), GraspEnergyWorkspace(model.architecture()));
  pool.parallel_for(static_cast<int>(poses.size()), [&](int i, int thread) {
    out[i] = evaluate_grasp(model, index, poses[i], sigma, with_pose_gradient, workspaces[thread]);
  });
  return out;
}

}  // namespace agdds::inference
