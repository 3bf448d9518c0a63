#pragma once
// Training of a Gaussian map on a set of observed frames (method.md section 1): each step renders
// one frame, evaluates the reference TrainingLoss, backpropagates through the renderer and takes
// one GaussianAdam step. Every refine_every steps the map is refined:
//   - prune: Gaussians with opacity sigmoid(logit) < prune_opacity are removed;
//   - duplicate: among the survivors, those whose mean gradient norm (||dL/d mean||, world frame,
//     averaged over the steps since the last refinement in which the Gaussian got a non-zero
//     gradient) is above densify_grad_threshold are cloned, at most the top densify_top_fraction
//     of the survivors (largest norms first, ties to the lower row). The clone copies every
//     parameter and is moved by clone_offset_sigmas x its sigma against the mean accumulated
//     gradient direction (the descent direction), so the pair separates where the map is
//     under-fitted. With split_sigma_m > 0 a chosen Gaussian larger than that (sigma) is split
//     instead, as 3DGS splits large ones: both halves take sigma / 1.6 and sit +- clone_offset_sigmas
//     x the old sigma along that direction (deterministic, no sampling). This is a simplified 3DGS
//     densification (no view-space gradient).
// With opacity_reset_every > 0, after every step whose 1-based count is opacity_reset_at modulo
// opacity_reset_every, every opacity above opacity_reset_value is lowered to it and the opacity
// moments are zeroed (3DGS's opacity reset: Gaussians the views need climb back, the rest are
// pruned at a later refinement). Off by default.
// Survivors keep their order and their Adam moments, clones are appended after them with zero
// moments (GaussianAdam::remap_rows); the gradient statistics restart after each refinement.
// Pixels a frame marks as ignored count as observing exactly what the map renders there.
// Frame order: the frames are visited in epochs, each epoch a permutation of all frames drawn from
// a SplitMix64 stream seeded with `seed` (own Fisher-Yates, so the order does not depend on the
// standard library). Same frames (added in the same order), settings and seed give bitwise the
// same map (the renderer and loss are deterministic for a given thread count).

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "agdds/mapping/adam.hpp"
#include "agdds/mapping/training_frame.hpp"
#include "agdds/mapping/training_loss.hpp"
#include "agdds/splat/gaussian_map.hpp"
#include "agdds/splat/render_images.hpp"
#include "agdds/splat/splat_renderer.hpp"

namespace agdds::mapping {

struct MapTrainerSettings {
  AdamSettings adam;                     ///< optimiser (set means_decay_steps to the run length)
  LossWeights loss;                      ///< reference weights by default
  int thread_count = 1;                  ///< renderer, Adam and loss threads, >= 1
  int refine_every = 500;                ///< steps between refinements, >= 1
  double prune_opacity = 0.005;          ///< prune below this opacity, in [0, 1)
  double densify_grad_threshold = 2e-4;  ///< duplicate above this mean ||dL/d mean||, >= 0
  double densify_top_fraction = 0.05;    ///< at most this fraction of survivors duplicated, in [0, 1]
  double clone_offset_sigmas = 0.5;      ///< clone offset in units of the Gaussian's sigma, >= 0
  double split_sigma_m = 0.0;            ///< split rather than clone above this sigma (m); 0 = never
  int max_gaussians = 1000000;           ///< no duplication beyond this count, >= 0
  int opacity_reset_every = 0;           ///< steps between opacity resets; 0 = never
  int opacity_reset_at = 0;              ///< the reset's step count modulo opacity_reset_every, in [0, every)
  double opacity_reset_value = 0.01;     ///< opacities are lowered to at most this, in (prune_opacity, 1)
  std::uint64_t seed = 0;                ///< frame order

  /// Empty string when usable, else the reason.
  std::string validate() const;
};

/// What one refinement did.
struct RefineStats {
  int pruned = 0;
  int duplicated = 0;  ///< clones and splits (each adds one Gaussian)
  int split = 0;       ///< of those, splits
};

class MapTrainer {
 public:
  /// (step, loss, num_gaussians): step is the 0-based global index of the step just taken, loss its
  /// LossTerms::total (before the Adam update), num_gaussians the map size after the step (and after
  /// the refinement, when the step triggered one).
  using ProgressCallback = std::function<void(int step, double loss, int num_gaussians)>;

  /// Preconditions (throw std::invalid_argument): settings.validate() and initial_map.validate()
  /// are empty.
  MapTrainer(splat::GaussianMap initial_map, const MapTrainerSettings& settings = {});

  /// Adds an observed view. Precondition (throws std::invalid_argument): frame.validate() is empty.
  /// A frame added mid-run joins the cycle at the start of the next epoch.
  void add_frame(TrainingFrame frame);

  /// Takes `steps` (>= 0) training steps, refining after every step whose 1-based global count is a
  /// multiple of refine_every. Returns the loss terms of the last step (zeros when steps == 0).
  /// Precondition (throws std::logic_error): at least one frame was added, when steps > 0.
  LossTerms train(int steps, const ProgressCallback& progress = {});

  /// One refinement now (prune + duplicate as above), with the statistics gathered so far.
  RefineStats refine();

  /// Lowers every opacity above opacity_reset_value to it and zeroes the opacity moments; returns
  /// how many were lowered.
  int reset_opacities();

  /// Appends `extra` Gaussians after the current ones (zero Adam moments, empty gradient
  /// statistics), e.g. for parts of a new view the map does not explain yet. Precondition
  /// (throws std::invalid_argument): extra.validate() is empty.
  void add_gaussians(const splat::GaussianMap& extra);

  /// Restarts the means learning-rate decay (GaussianAdam::restart_means_schedule).
  void restart_means_schedule() { adam_.restart_means_schedule(); }

  const splat::GaussianMap& map() const { return map_; }
  const GaussianAdam& optimizer() const { return adam_; }
  const std::vector<TrainingFrame>& frames() const { return frames_; }
  const MapTrainerSettings& settings() const { return settings_; }
  /// Steps taken so far over all train() calls.
  int step_count() const { return step_; }
  /// Totals over all refinements so far.
  const RefineStats& refine_totals() const { return totals_; }
  /// Opacity resets done by train() so far.
  int opacity_resets() const { return opacity_resets_; }

 private:
  int next_frame_index();
  /// `frame`, or a copy in scratch_frame_ whose ignored pixels hold the last render's values.
  const TrainingFrame& with_ignored_pixels_as_rendered(const TrainingFrame& frame);

  MapTrainerSettings settings_;
  splat::GaussianMap map_;
  GaussianAdam adam_;
  splat::SplatRenderer renderer_;
  TrainingLoss loss_;
  std::vector<TrainingFrame> frames_;

  std::uint64_t rng_state_;
  std::vector<int> order_;  ///< current epoch's permutation
  std::size_t order_pos_ = 0;
  int step_ = 0;
  RefineStats totals_;
  int opacity_resets_ = 0;

  // Gradient statistics since the last refinement, one entry per Gaussian.
  std::vector<double> grad_norm_sum_;
  std::vector<int> grad_count_;
  std::vector<double> grad_dir_sum_;  ///< 3 per Gaussian: summed dL/d mean

  splat::RenderImages rendered_, dL_;
  TrainingFrame scratch_frame_;
  splat::GaussianGradient grad_;
};

using frames::rgb_psnr;  // PSNR of a render against a frame (common/frames)

}  // namespace agdds::mapping
