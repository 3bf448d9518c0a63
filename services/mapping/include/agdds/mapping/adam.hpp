#pragma once
// Adam over a Gaussian map, one parameter group per kind (means, log-scales, opacity logits,
// colours, target logits), each with its own learning rate as in the 3DGS reference. The update is
// PyTorch's Adam (no weight decay, no amsgrad):
//   m = b1 m + (1 - b1) g,  v = b2 v + (1 - b2) g^2,
//   p -= (lr / (1 - b1^t)) * m / (sqrt(v) / sqrt(1 - b2^t) + eps)
// with t the number of steps taken (shared by all groups, kept across densification like 3DGS).
// The means' learning rate decays log-linearly from its initial to its final value over
// means_decay_steps steps and stays there; restart_means_schedule() starts that decay again (the
// mapping service does so for each new view, whose new Gaussians need the larger steps).

#include <memory>
#include <string>
#include <vector>

#include "agdds/splat/gaussian_map.hpp"
#include "agdds/splat/thread_pool.hpp"

namespace agdds::mapping {

struct AdamSettings {
  double scene_extent_m = 1.0;              ///< > 0; the means' learning rates scale with it
  double means_lr_per_extent = 1.6e-4;      ///< initial means lr = this x scene_extent_m (metres per step)
  double means_final_fraction = 0.01;       ///< final means lr = initial x this, in (0, 1]
  int means_decay_steps = 1000;             ///< >= 1; steps over which the means lr decays
  double log_scales_lr = 5e-3;
  double opacity_logits_lr = 5e-2;
  double colors_lr = 2.5e-3;
  double target_logits_lr = 2.5e-3;
  double beta1 = 0.9;                       ///< in [0, 1)
  double beta2 = 0.999;                     ///< in [0, 1)
  double eps = 1e-15;                       ///< > 0

  /// Empty string when usable, else the reason (every lr finite and >= 0, ranges as documented).
  std::string validate() const;
};

/// Means learning rate for the step with 0-based index `step` (clamped to [0, means_decay_steps]):
/// exp((1 - f) log(lr0) + f log(lr1)), f = step / means_decay_steps.
double means_learning_rate(const AdamSettings& settings, int step);

class GaussianAdam {
 public:
  /// Zero moments for `gaussian_count` Gaussians; step() splits each group over `thread_count`
  /// threads (the update is element-wise, so the result does not depend on it).
  /// Preconditions (throw std::invalid_argument): settings.validate() is empty,
  /// gaussian_count >= 0, thread_count >= 1.
  GaussianAdam(const AdamSettings& settings, int gaussian_count, int thread_count = 1);

  /// One Adam step on every parameter of `map` with gradient `grad` (dL/d parameter, as from
  /// SplatRenderer::backward). Preconditions (throw std::invalid_argument, nothing changed): map,
  /// grad and the optimiser state have the same Gaussian count (in every member); grad is finite.
  /// The map's own values are the caller's to keep finite.
  void step(splat::GaussianMap& map, const splat::GaussianGradient& grad);

  /// Rebuilds the state after pruning or densification: new row r takes the moments of old row
  /// source_row[r], or zero moments where source_row[r] == -1 (3DGS gives new Gaussians zero
  /// state). The step count is kept. Precondition: every entry is -1 or a valid old row.
  void remap_rows(const std::vector<int>& source_row);

  /// Zero first and second moments of every opacity logit (3DGS's opacity reset restarts them
  /// with the values it lowers). The other groups and the step count are kept.
  void zero_opacity_moments();

  /// Gaussians the state is sized for.
  int size() const { return static_cast<int>(log_scales_.m.size()); }
  /// Steps taken so far (t of the bias correction).
  int step_count() const { return step_count_; }
  /// The means learning rate the next step() will use.
  double next_means_learning_rate() const { return means_learning_rate(settings_, step_count_ - schedule_start_); }
  /// The means learning rate decays from its initial value again, starting with the next step.
  /// The bias correction keeps its step count.
  void restart_means_schedule() { schedule_start_ = step_count_; }
  const AdamSettings& settings() const { return settings_; }

  /// First/second moments of one group, flattened row-major (for tests and checkpoints).
  struct Moments {
    std::vector<float> m, v;
  };
  const Moments& means_moments() const { return means_; }
  const Moments& log_scales_moments() const { return log_scales_; }
  const Moments& opacity_logits_moments() const { return opacity_logits_; }

 private:
  AdamSettings settings_;
  std::unique_ptr<splat::ThreadPool> pool_;
  int step_count_ = 0;
  int schedule_start_ = 0;  ///< step count at the last restart_means_schedule()
  Moments means_, log_scales_, opacity_logits_, colors_, target_logits_;
};

}  // namespace agdds::mapping
