#pragma once
// Training of the grasp energy model (docs/grasp_model.md, Training), as the authors train theirs:
//  - dual denoising score matching: a success is noised through E_S, a failure through E_F.
//    k ~ U(k_min, k_max), sigma(k) = sqrt((0.5^{2k} - 1) / (2 ln 0.5)), z ~ N(0, I_6),
//    g~ = apply_grasp_step(g, sigma z) (the model's tangent: translation x8, left rotation), and
//    L_sm = mean_j |grad_j E(g~, sigma) - z_j / sigma| with grad E in that tangent (L1, the authors').
//    Its parameter gradient, sum_j sign(r_j) d/dtheta grad_j E / 6, is the derivative of grad E
//    along the direction s = sign(r): the finite-difference form
//      (dE/dtheta(step(g~, eps s)) - dE/dtheta(step(g~, -eps s))) / (2 eps) / 6,
//    which needs only the model's first-order parameter gradients. The loss value itself uses the
//    model's exact pose gradient.
//  - dual average-precision loss at low noise: 1/2 (1 - AP(p_S; successes)) + 1/2 (1 - AP(p_F; failures))
//    with the quantised differentiable AP (average_precision.hpp) over the batch.
//  - the learned temperature (the model's last parameter) enters through E = -e^T log p.
//  - Adam over the flat parameter vector.
//  - augmentation: each item sees its map and grasp turned about the vertical by one of the
//    TrainingDataSettings::yaw_copies yaws (drawn per item); validation sees them as recorded.
// Determinism: every random draw of an item comes from its own stream (step, position in batch),
// items go in fixed chunks whose gradients are summed in chunk order, so the weights are bitwise
// the same for any thread count; a run resumed from a checkpoint equals an uninterrupted one.

#include <cstdint>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "agdds/inference/grasp_energy_model.hpp"
#include "grasp_training_data.hpp"

namespace agdds::splat {
class ThreadPool;
}

namespace agdds::grasp_training {

struct TrainingSettings {
  std::uint64_t seed = 1;
  int epochs = 20;
  int batch_size = 128;                 ///< items (grasp x map) per Adam step
  double learning_rate = 1e-3;
  double learning_rate_decay = 0.5;     ///< multiplied in every decay_every_epochs (0 = never)
  int decay_every_epochs = 0;
  double adam_beta1 = 0.9, adam_beta2 = 0.999, adam_epsilon = 1e-8;
  double score_matching_weight = 0.1;   ///< authors' weight
  double average_precision_weight = 1.0;
  int average_precision_bins = 25;      ///< authors' quantisation
  double score_k_min = 1e-5, score_k_max = 1.0;  ///< noise phase of score matching
  double ap_k_min = 1e-6, ap_k_max = 0.01;       ///< noise phase of the AP loss
  double validation_k = 1e-3;           ///< noise phase at which validation evaluates p_S
  double finite_difference_step = 1e-4; ///< eps of the finite-difference form (tangent units)
  int chunk_size = 8;                   ///< items per task; fixed, so sums do not depend on threads
  int max_validation_items = 0;         ///< 0 = every validation item

  /// Throws std::invalid_argument naming the first setting out of range.
  void validate() const;
  /// Every setting that shapes the result except epochs and max_validation_items, as text (a
  /// checkpoint only continues a run with the same one; more epochs may be asked for).
  std::string fingerprint() const;
};

/// sigma(k) = sqrt((0.5^{2k} - 1) / (2 ln 0.5)) (the sampler's schedule, langevin_sigma).
double noise_sigma(double k);

/// One noise draw of score matching.
struct ScoreMatchingNoise {
  double sigma = 0.0;
  Vector6d z = Vector6d::Zero();
};

/// k ~ U(k_min, k_max) then z ~ N(0, I_6), from `rng` in that order.
ScoreMatchingNoise draw_score_matching_noise(double k_min, double k_max, std::mt19937_64& rng);

/// The score-matching loss of one grasp, exact: mean_j |grad_j E(g~) - z_j / sigma| with grad E the
/// model's exact pose gradient in the scaled tangent; E = E_S for a success, E_F for a failure.
/// g~ = apply_grasp_step(centre_T_tcp, sigma z).
double score_matching_loss(const inference::GraspEnergyModel& model, const inference::ScenePointIndex& index,
                           const Pose& centre_T_tcp, bool success, const ScoreMatchingNoise& noise,
                           inference::GraspEnergyWorkspace& workspace);

/// The same loss, and `weight` x its parameter gradient in the finite-difference form (see above)
/// added to *parameter_gradient (size parameter_count()). Returns the loss.
double score_matching_loss_and_gradient(const inference::GraspEnergyModel& model, const inference::ScenePointIndex& index,
                                        const Pose& centre_T_tcp, bool success, const ScoreMatchingNoise& noise,
                                        double finite_difference_step, double weight,
                                        inference::GraspEnergyWorkspace& workspace, Eigen::VectorXd* parameter_gradient);

/// Losses of one batch (means over its items; the AP loss is over the batch).
struct BatchLoss {
  double total = 0.0, score_matching = 0.0, average_precision = 0.0;
};

/// Per-thread scratch of the trainer.
struct TrainingScratch {
  std::vector<inference::GraspEnergyWorkspace> workspaces;  ///< one per thread
  std::vector<Eigen::VectorXd> chunk_gradients;             ///< one per chunk of a batch
};

/// The loss of `batch` and its gradient (written into *gradient). Items draw from the streams
/// sample_stream_seed(step_seed, position). Deterministic for any thread count.
BatchLoss batch_loss_and_gradient(const inference::GraspEnergyModel& model, const TrainingData& data,
                                  const std::vector<TrainingItem>& batch, const TrainingSettings& settings,
                                  std::uint64_t step_seed, splat::ThreadPool& pool, TrainingScratch& scratch,
                                  Eigen::VectorXd* gradient);

/// p_S (at sigma(validation_k), the clean grasp) of each item, in item order.
std::vector<double> predict_success(const inference::GraspEnergyModel& model, const TrainingData& data,
                                    const std::vector<TrainingItem>& items, double sigma, splat::ThreadPool& pool);

/// Adam over a flat vector (bias-corrected, as Kingma and Ba).
struct AdamState {
  Eigen::VectorXd first_moment, second_moment;
  std::int64_t step = 0;
};
void adam_update(const Eigen::VectorXd& gradient, double learning_rate, const TrainingSettings& settings, AdamState& state,
                 Eigen::VectorXd& parameters);

/// One finished epoch.
struct EpochRecord {
  int epoch = 0;  ///< 1-based
  double loss = 0.0, score_matching_loss = 0.0, average_precision_loss = 0.0;  ///< train means over the epoch
  double validation_ap_success = 0.0;   ///< exact AP of p_S, successes positive
  double validation_ece_success = 0.0;  ///< ECE of p_S, 15 bins
  double validation_ap_failure = 0.0;   ///< exact AP of p_F, failures positive
  double seconds = 0.0;                 ///< wall time of the epoch (not part of the result)
};

/// Validation figures of a model on `items`.
struct ValidationFigures {
  double ap_success = 0.0, ece_success = 0.0, ap_failure = 0.0, mean_p_success = 0.0, success_rate = 0.0;
  int item_count = 0;
};
ValidationFigures validate_model(const inference::GraspEnergyModel& model, const TrainingData& data,
                                 const std::vector<TrainingItem>& items, double sigma, splat::ThreadPool& pool);

/// The training loop with its state; save/load make a stopped run continue exactly.
class GraspTrainer {
 public:
  /// Preconditions: settings valid, data has train items with both labels (std::invalid_argument).
  /// `data` must outlive the trainer (it is not copied).
  GraspTrainer(const TrainingSettings& settings, const TrainingData& data, inference::GraspEnergyModel model);

  /// Runs one epoch (shuffled by (seed, epoch)) and validates. Returns its record.
  EpochRecord run_epoch(splat::ThreadPool& pool);
  int epochs_done() const { return epochs_done_; }
  bool finished() const { return epochs_done_ >= settings_.epochs; }
  const std::vector<EpochRecord>& history() const { return history_; }
  const inference::GraspEnergyModel& model() const { return model_; }

  /// Writes the full state (parameters, Adam moments and step, epochs done, history) to `path`
  /// atomically (temporary file + rename). Throws std::runtime_error.
  void save_checkpoint(const std::string& path) const;
  /// Restores a state saved by save_checkpoint; the data hash, the settings' fingerprint, the seed
  /// and the parameter count must match
  /// (std::runtime_error naming the mismatch).
  void load_checkpoint(const std::string& path);

 private:
  TrainingSettings settings_;
  const TrainingData& data_;
  inference::GraspEnergyModel model_;
  AdamState adam_;
  int epochs_done_ = 0;
  std::vector<EpochRecord> history_;
  std::vector<TrainingItem> train_items_, validation_items_;
  TrainingScratch scratch_;
  Eigen::VectorXd gradient_;
};

}  // namespace agdds::grasp_training
