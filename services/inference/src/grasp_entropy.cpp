#include "agdds/inference/grasp_entropy.hpp"

#include <cmath>
#include <stdexcept>

#include "agdds/splat/thread_pool.hpp"
#include "pose_check.hpp"

namespace agdds::inference {

EntropyGradientWeights entropy_gradient_weights(const std::vector<double>& h, const std::vector<double>& w) {
  if (h.empty()) throw std::invalid_argument("entropy_gradient_weights: no samples");
  if (h.size() != w.size()) throw std::invalid_argument("entropy_gradient_weights: entropy and weights differ in size");
  double total = 0.0;
  for (size_t i = 0; i < h.size(); ++i) {
    if (!std::isfinite(h[i]) || !std::isfinite(w[i]) || w[i] < 0.0)
      throw std::invalid_argument("entropy_gradient_weights: values must be finite, weights >= 0");
    total += w[i];
  }
  if (!(total > 0.0)) throw std::invalid_argument("entropy_gradient_weights: weights sum to zero");
  EntropyGradientWeights out;
  out.on_entropy_gradient.resize(h.size());
  out.on_energy_gradient.resize(h.size());
  for (size_t i = 0; i < h.size(); ++i) {
    out.on_entropy_gradient[i] = w[i] / total;
    out.eta += out.on_entropy_gradient[i] * h[i];
  }
  for (size_t i = 0; i < h.size(); ++i) out.on_energy_gradient[i] = out.on_entropy_gradient[i] * (out.eta - h[i]);
  return out;
}

GraspEntropyGradient grasp_entropy_gradient(const GraspEnergyModel& model, const ScenePoints& points,
                                            const ScenePointIndex& index, const std::vector<Pose>& poses, double sigma,
                                            splat::ThreadPool& pool) {
  if (poses.empty()) throw std::invalid_argument("grasp_entropy_gradient: no samples");
  if (!(sigma > 0.0) || !std::isfinite(sigma)) throw std::invalid_argument("grasp_entropy_gradient: sigma must be finite and > 0");
  if (index.point_count(PointSet::kTarget) != points.target.cols() ||
      index.point_count(PointSet::kBackground) != points.background.cols())
    throw std::invalid_argument("grasp_entropy_gradient: the index was not built from these points");
  for (const Pose& g : poses) check_grasp_pose(g, "grasp_entropy_gradient");
  const int N = static_cast<int>(poses.size());
  std::vector<GraspEnergyWorkspace> workspaces(pool.thread_count(), GraspEnergyWorkspace(model.architecture()));

  // Pass 1: h_i, E_S,i (eta needs all of them before any sample's coefficient is known).
  std::vector<GraspLogits> logits(N);
  std::vector<GraspHeadOutput> heads(N);
  pool.parallel_for(N, [&](int i, int t) {
    logits[i] = model.forward(index, poses[i], sigma, workspaces[t]);
    heads[i] = evaluate_head(logits[i].a_success, logits[i].a_failure, model.log_temperature(), model.architecture().head,
                             model.calibration());
  });
  GraspEntropyGradient out;
  out.entropy.resize(N);
  out.p_success.resize(N);
  out.energy_success.resize(N);
  for (int i = 0; i < N; ++i) {
    out.entropy[i] = heads[i].entropy;
    out.p_success[i] = heads[i].p_success;
    out.energy_success[i] = heads[i].energy_success;
  }
  const EntropyGradientWeights c = entropy_gradient_weights(out.entropy, std::vector<double>(N, 1.0));
  out.eta = c.eta;

  // Pass 2: one backward per sample into its chunk's buffers (fixed chunks: thread-count independent).
  constexpr int kChunk = 16;
  const int chunks = (N + kChunk - 1) / kChunk;
  std::vector<Eigen::Matrix3Xd> d_target(chunks, Eigen::Matrix3Xd::Zero(3, points.target.cols()));
  std::vector<Eigen::Matrix3Xd> d_background(chunks, Eigen::Matrix3Xd::Zero(3, points.background.cols()));
  pool.parallel_for(chunks, [&](int chunk, int t) {
    LogitGradientSinks sinks;
    sinks.target_points = &d_target[chunk];
    sinks.background_points = &d_background[chunk];
    for (int i = chunk * kChunk; i < std::min(N, (chunk + 1) * kChunk); ++i) {
      const GraspHeadOutput& h = heads[i];
      double u[2];
      for (int k = 0; k < 2; ++k)
        u[k] = c.on_entropy_gradient[i] * h.d_entropy_d_a[k] + c.on_energy_gradient[i] * h.d_energy_success_d_a[k];
      model.forward(index, poses[i], sigma, workspaces[t]);  // restore this sample's activations
      model.backward(index, poses[i], u[0], u[1], workspaces[t], sinks);
    }
  });
  out.d_eta_d_target = Eigen::Matrix3Xd::Zero(3, points.target.cols());
  out.d_eta_d_background = Eigen::Matrix3Xd::Zero(3, points.background.cols());
  for (int k = 0; k < chunks; ++k) {
    out.d_eta_d_target += d_target[k];
    out.d_eta_d_background += d_background[k];
  }
  return out;
}

}  // namespace agdds::inference
