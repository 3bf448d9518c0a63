#include "agdds/inference/grasp_inference.hpp"

#include <algorithm>
#include <chrono>
#include <numeric>

#include "agdds/grasp/gripper.hpp"
#include "agdds/inference/grasp_entropy.hpp"
#include "agdds/inference/grasp_sampling.hpp"
#include "agdds/splat/thread_pool.hpp"

namespace agdds::inference {

GraspInference::GraspInference(GraspModelFile model, MapPointSettings points, int threads)
    : model_(std::move(model)), point_settings_(points), pool_(std::make_unique<splat::ThreadPool>(std::max(1, threads))) {
  if (const std::string why = point_settings_.validate(); !why.empty()) throw std::invalid_argument("MapPointSettings: " + why);
}

GraspInference::~GraspInference() = default;

namespace {

// The fingers' sweep in the tcp frame, grown by margin_m: |y| < finger width / 2, z over the finger
// length, |x| < the stroke.
bool in_finger_sweep(const Eigen::Vector3d& p_tcp, double margin_m) {
  using G = grasp::PandaLikeGripper;
  return std::abs(p_tcp.y()) <= 0.5 * G::kFingerWidthM + margin_m && p_tcp.z() >= G::kFingerBaseZM - margin_m &&
         p_tcp.z() <= G::kFingerBaseZM + G::kFingerLengthM + margin_m && std::abs(p_tcp.x()) <= G::kFingerStrokeM + margin_m;
}

}  // namespace

double predicted_width_m(const ScenePoints& points, const Pose& centre_T_tcp) {
  const Pose tcp_T_centre = centre_T_tcp.inverse();
  double lo = 1e9, hi = -1e9;
  for (int k = 0; k < points.target.cols(); ++k) {
    const Eigen::Vector3d p = tcp_T_centre * points.target.col(k);
    if (!in_finger_sweep(p, 0.0)) continue;
    lo = std::min(lo, p.x()), hi = std::max(hi, p.x());
  }
  return hi >= lo ? hi - lo : 0.0;
}

bool finger_sweep_holds_any(const Eigen::Matrix3Xd& points, const Pose& parent_T_tcp, double margin_m) {
  const Pose tcp_T_parent = parent_T_tcp.inverse();
  for (int k = 0; k < points.cols(); ++k)
    if (in_finger_sweep(tcp_T_parent * points.col(k), margin_m)) return true;
  return false;
}

Expected<GraspSampleResult> GraspInference::sample(const splat::GaussianMap& map, const GraspRequest& r) const {
  const auto t0 = std::chrono::steady_clock::now();
  if (r.num_grasps < 1 || r.num_grasps > kMaxGraspsPerRequest)
    return Failure::invalid_argument("num_grasps must be in 1.." + std::to_string(kMaxGraspsPerRequest) + ", got " +
                                     std::to_string(r.num_grasps));
  if (r.langevin_steps < 1 || r.langevin_steps > kMaxLangevinSteps)
    return Failure::invalid_argument("langevin_steps must be in 1.." + std::to_string(kMaxLangevinSteps) + ", got " +
                                     std::to_string(r.langevin_steps));
  if (r.fit_steps < 0 || r.fit_steps > kMaxLangevinSteps)
    return Failure::invalid_argument("fit_steps must be in 0.." + std::to_string(kMaxLangevinSteps) + ", got " +
                                     std::to_string(r.fit_steps));
  Expected<MapPointSet> extracted = extract_map_points(map, point_settings_);
  if (!extracted) return extracted.failure();
  const MapPointSet& set = *extracted;

  const GraspEnergyModel& model = model_.model;
  const ScenePointIndex index = model.make_index(set.points);
  LangevinSettings ls;
  ls.sample_count = r.num_grasps;
  ls.annealed_steps = r.langevin_steps;
  ls.fit_steps = r.fit_steps;
  ls.seed = r.seed;
  const LangevinResult samples = sample_grasps(model, index, ls, *pool_);
  const std::vector<GraspEvaluation> eval = evaluate_batch(model, index, samples.grasps, samples.final_sigma, false, *pool_);

  GraspSampleResult out;
  out.target_points = static_cast<int>(set.points.target.cols());
  out.background_points = static_cast<int>(set.points.background.cols());
  std::vector<int> order(samples.grasps.size());
  std::iota(order.begin(), order.end(), 0);
  // Ties keep the sample order, so the result does not depend on the sort implementation.
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return eval[a].head.p_success > eval[b].head.p_success; });
  double eta = 0;
  for (const auto& e : eval) eta += e.head.entropy;
  out.mean_entropy = eta / static_cast<double>(eval.size());
  for (int i : order) {
    ScoredGrasp g;
    g.world_T_tcp = samples.grasps[i];
    g.world_T_tcp.translation() += set.points.centre_world;
    g.width_m = predicted_width_m(set.points, samples.grasps[i]);
    g.p_success = eval[i].head.p_success;
    g.p_failure = eval[i].head.p_failure;
    g.entropy = eval[i].head.entropy;
    g.energy = eval[i].head.energy_success;
    out.grasps.push_back(g);
  }
  if (r.with_entropy_gradient) {
    const GraspEntropyGradient grad =
        grasp_entropy_gradient(model, set.points, index, samples.grasps, samples.final_sigma, *pool_);
    out.mean_entropy = grad.eta;
    out.gradient.num_gaussians = map.size();
    auto add = [&](const std::vector<int>& idx, const Eigen::Matrix3Xd& d) {
      for (std::size_t k = 0; k < idx.size(); ++k) {
        out.gradient.indices.push_back(static_cast<std::uint32_t>(idx[k]));
        for (int c = 0; c < 3; ++c) out.gradient.grad_means.push_back(static_cast<float>(d(c, static_cast<int>(k))));
      }
    };
    add(set.target_index, grad.d_eta_d_target);
    add(set.background_index, grad.d_eta_d_background);
  }
  out.compute_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace agdds::inference
