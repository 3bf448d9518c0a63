#pragma once
// One episode's map as the mapping service builds it (method.md sections 1-2): views arrive one at
// a time; once min_views exist, every new view triggers a training run of steps_per_view steps on
// all views so far, which produces the next map version and its H_D (the Fisher diagonal over the
// means summed over the captured views, recomputed for the trained map).
//
// How the map grows: the first run initialises the map from all views so far by RGB-D
// unprojection (initialize_from_rgbd); every later run first seeds Gaussians from the pixels of
// each new view that the current map does not explain (rendered alpha below
// seed_alpha_threshold, with a depth return), then restarts the means learning-rate decay and
// trains. No DDS here: the service adapter feeds views and publishes what train() returns.

#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "agdds/mapping/map_trainer.hpp"
#include "agdds/mapping/rgbd_initialization.hpp"
#include "agdds/mapping/training_frame.hpp"
#include "agdds/splat/fisher_diagonal.hpp"
#include "agdds/splat/splat_renderer.hpp"

namespace agdds::mapping {

struct MappingSettings {
  int min_views = 2;                   ///< training starts once this many views exist, >= 1
  int steps_per_view = 1000;           ///< steps of each training run, >= 0
  int progress_every = 50;             ///< progress callback period in steps, >= 1
  double seed_alpha_threshold = 0.5;   ///< new-view pixels rendered below this alpha seed Gaussians, in [0, 1]
  /// 3DGS's opacity reset once per fit: after this many steps of each view's fit (every
  /// steps_per_view steps) opacities are lowered to trainer.opacity_reset_value; 0 = never (the
  /// default: the dataset's maps and the shipped grasp model were made without it). In
  /// [0, steps_per_view); it sets trainer.opacity_reset_every and _at.
  int opacity_reset_at = 0;
  RgbdInitSettings init;               ///< initial map and seeded Gaussians
  /// Training settings; adam.scene_extent_m <= 0 (the default here) takes it from the initial map
  /// (scene_extent_m below), adam.means_decay_steps is set to steps_per_view.
  MapTrainerSettings trainer = [] {
    MapTrainerSettings t;
    t.adam.scene_extent_m = 0.0;
    return t;
  }();
  splat::FisherSettings fisher;        ///< what H_v counts (depth only by default)

  /// Empty string when usable, else the reason.
  std::string validate() const;
  /// `trainer` with opacity_reset_at applied (what the session's MapTrainer gets, before the
  /// scene extent and the means schedule are filled in).
  MapTrainerSettings trainer_settings() const;
};

/// What one training run produced.
struct MapVersion {
  std::uint64_t version = 0;           ///< 1 for the first run, +1 per run
  std::vector<std::uint32_t> view_ids; ///< the views it was fitted to, in arrival order
  splat::GaussianMap map;
  splat::FisherDiagonal h_d;           ///< sum over view_ids of H_v at this map
  int total_steps = 0;                 ///< optimiser steps since the episode started
  double final_loss = 0.0;             ///< loss of the last step
  int seeded_gaussians = 0;            ///< Gaussians added from new views in this run
  RefineStats refine_totals;           ///< pruned / duplicated since the episode started
};

class MappingSession {
 public:
  /// (step within this run (1-based), steps of the run, loss, Gaussians).
  using Progress = std::function<void(int step, int total, double loss, int num_gaussians)>;

  /// Precondition (throws std::invalid_argument): settings.validate() is empty.
  MappingSession(std::string episode_id, const MappingSettings& settings);

  const std::string& episode_id() const { return episode_id_; }

  /// Adds a view. Returns "" when accepted, else why not (the session is then unchanged): the
  /// frame is invalid, its view id was seen before, its size differs from the first view's, or it
  /// has no depth return outside ignored pixels.
  std::string add_view(std::uint32_t view_id, TrainingFrame frame);

  /// Views added but not trained on yet, when at least min_views exist.
  bool ready_to_train() const;

  /// Runs one training run (see the header comment). Returns nullopt when `cancel` became true (it
  /// is checked every progress_every steps; the session is then in an unspecified but valid state
  /// and should be dropped). Precondition (throws std::logic_error): ready_to_train().
  std::optional<MapVersion> train(const Progress& progress = {}, const std::atomic<bool>* cancel = nullptr);

  /// The last version train() returned (nullopt before the first run).
  const std::optional<MapVersion>& latest() const { return latest_; }
  int view_count() const { return static_cast<int>(frames_.size()); }
  /// The views in arrival order (what the trainer sees).
  const std::vector<TrainingFrame>& frames() const { return frames_; }
  const std::vector<std::uint32_t>& view_ids() const { return view_ids_; }

 private:
  splat::GaussianMap seed_from_unexplained_pixels(const TrainingFrame& frame);
  splat::FisherDiagonal sum_fisher_over_views(const splat::GaussianMap& map);

  std::string episode_id_;
  MappingSettings settings_;
  std::vector<TrainingFrame> frames_;
  std::vector<std::uint32_t> view_ids_;
  std::size_t trained_views_ = 0;  ///< frames_[0, trained_views_) are in the trainer
  std::optional<MapTrainer> trainer_;
  splat::SplatRenderer renderer_;  ///< for seeding and H_D (the trainer has its own)
  splat::RenderImages scratch_;
  std::optional<MapVersion> latest_;
};

/// Why a valid frame cannot join an episode as view `view_id`, or "" when it can: the id is in
/// `seen_ids`, its size differs from the episode's first view (first_width x first_height; 0 x 0
/// before the first), or it has no depth return. MappingSession::add_view applies it; the service
/// applies it when a frame arrives, before the session sees the frame.
std::string new_view_refusal(std::uint32_t view_id, const TrainingFrame& frame,
                             const std::vector<std::uint32_t>& seen_ids, int first_width, int first_height);

/// Half the diagonal of the axis-aligned box around the map's means (0 for fewer than 2): the
/// "scene extent" the means learning rate scales with.
double scene_extent_m(const splat::GaussianMap& map);

}  // namespace agdds::mapping
