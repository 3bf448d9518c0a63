#pragma once
// What the inference service computes for one request, without DDS: the grasp model applied to a
// GaussianMap. The map's point set (extract_map_points), N grasps by annealed Langevin on E_S,
// each grasp's calibrated p_S, p_F, entropy, energy and a predicted opening width, sorted by p_S;
// and, when asked, the gradient of the mean grasp entropy eta with respect to the Gaussian means
// (docs/method.md, grasp entropy), keyed by Gaussian index for the view score.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "agdds/expected/expected.hpp"
#include "agdds/inference/grasp_model_file.hpp"
#include "agdds/inference/langevin.hpp"
#include "agdds/inference/map_point_set.hpp"
#include "agdds/splat/gaussian_map.hpp"

namespace agdds::splat {
class ThreadPool;
}

namespace agdds::inference {

/// Largest N one request may ask for (memory and time grow linearly: docs/grasp_model.md).
constexpr int kMaxGraspsPerRequest = 4096;
/// Largest T and T_fit one request may ask for.
constexpr int kMaxLangevinSteps = 1000;

struct GraspRequest {
  int num_grasps = 512;       ///< N, 1..kMaxGraspsPerRequest (execution: 1024)
  int langevin_steps = 100;   ///< T, 1..kMaxLangevinSteps (execution: 70)
  int fit_steps = 50;         ///< T_fit, 0..kMaxLangevinSteps
  std::uint64_t seed = 1;     ///< same map, model and request -> the same grasps
  bool with_entropy_gradient = false;
};

struct ScoredGrasp {
  Pose world_T_tcp = Pose::Identity();
  double width_m = 0.0;    ///< object width between the fingers from the target points; 0 = unknown
  double p_success = 0.0, p_failure = 0.0, entropy = 0.0, energy = 0.0;
};

/// d eta / d mu for the Gaussians of the point set (the others have zero gradient).
struct MeanEntropyGradient {
  int num_gaussians = 0;             ///< of the map
  std::vector<std::uint32_t> indices;
  std::vector<float> grad_means;     ///< 3 per index
};

struct GraspSampleResult {
  std::vector<ScoredGrasp> grasps;   ///< sorted by p_success, best first
  double mean_entropy = 0.0;         ///< eta: the mean of h over the samples
  MeanEntropyGradient gradient;      ///< filled when the request asked for it
  int target_points = 0, background_points = 0;
  double compute_s = 0.0;            ///< wall time of sample()
};

class GraspInference {
 public:
  /// `threads` >= 1 for sampling and the gradient (results do not depend on it).
  GraspInference(GraspModelFile model, MapPointSettings points = {}, int threads = 2);
  ~GraspInference();

  /// Samples grasps for `map`. Failures (STATUS_INVALID_ARGUMENT) with the reason: N, T or T_fit
  /// out of range, a map that cannot condition the model (extract_map_points' reasons: empty, NaN,
  /// no target, too little of it).
  Expected<GraspSampleResult> sample(const splat::GaussianMap& map, const GraspRequest& request) const;

  const GraspModelFile& model() const { return model_; }

 private:
  GraspModelFile model_;
  MapPointSettings point_settings_;
  std::unique_ptr<splat::ThreadPool> pool_;
};

/// The opening the fingers need for the target points between them at `centre_T_tcp`: the extent
/// along the closing axis of the target points inside the fingers' sweep (|y| < finger width / 2,
/// z over the finger length, |x| < the stroke); 0 when none is there.
double predicted_width_m(const ScenePoints& points, const Pose& centre_T_tcp);

/// Whether any of `points` (columns, in the frame of parent_T_tcp's parent) lies inside the fingers'
/// sweep of predicted_width_m grown by margin_m on every side: false means the closing fingers
/// hold nothing of those points (training's empty-grasp negatives, docs/grasp_model.md).
bool finger_sweep_holds_any(const Eigen::Matrix3Xd& points, const Pose& parent_T_tcp, double margin_m);

}  // namespace agdds::inference
