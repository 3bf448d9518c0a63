#pragma once
// The grasp dataset as the trainer sees it (docs/grasp_model.md, Training): each scene record of
// the shards (tools/grasp_dataset) becomes its maps, each turned into the model's ScenePoints by the
// service's own extraction (inference::extract_map_points), and its labelled grasps. Every grasp
// pairs with every usable map of its scene, so the model learns from maps after 2..5 views.

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "agdds/inference/grasp_energy_model.hpp"
#include "agdds/inference/map_point_set.hpp"

namespace agdds::grasp_training {

using inference::Pose;
using inference::Vector6d;

enum class Split { kTrain = 0, kValidation = 1, kTest = 2 };
const char* to_string(Split split);

/// One map of a scene, ready for the model.
struct TrainingMap {
  int view_count = 0;                  ///< views fused into this map (2..5)
  inference::ScenePoints points;
  std::shared_ptr<const inference::ScenePointIndex> index;  ///< built once (model.make_index)
  /// Augmentation: yaw_indices[k] indexes the points turned by yaw_rad(k, size) about the world z
  /// axis through centre_world (gravity stays down, so the labels hold); [0] is `index`.
  std::vector<std::shared_ptr<const inference::ScenePointIndex>> yaw_indices;
};

/// Yaw of augmentation copy k of `count`: 2 pi k / count.
double yaw_rad(int k, int count);

/// One scene: its maps and its labelled grasps (poses relative to each map's centre_world are
/// formed at use: centre_T_tcp = world_T_tcp with the map's centre subtracted).
struct TrainingScene {
  std::uint64_t seed = 0;
  Split split = Split::kTrain;
  std::string kind;
  std::vector<TrainingMap> maps;
  std::vector<Pose> world_T_tcp;
  std::vector<std::uint8_t> success;   ///< 1: outcome "success"; 0: "drop" or "fail"
};

/// One training example: a grasp of a scene seen through one of its maps.
struct TrainingItem {
  int scene = 0, map = 0, grasp = 0;
};

struct TrainingDataSettings {
  inference::MapPointSettings map_points;  ///< the service's extraction settings
  /// Only scenes whose seed lies in one of these inclusive ranges (empty: every scene). Reproduces
  /// a run on a dataset that has grown since.
  std::vector<std::pair<std::uint64_t, std::uint64_t>> seed_ranges;
  /// Probabilities are clamped to [clamp, 1 - clamp] before the logit.
  double probability_clamp = 1e-4;
  /// Copies of every map turned about the vertical (training augmentation); 1 = none.
  int yaw_copies = 8;
  /// Empty-grasp negatives per scene (0 = none): failures known without physics, a labelled grasp
  /// of the scene moved 2-8 cm and turned (add_empty_grasp_negatives) until its fingers' sweep,
  /// grown by empty_grasp_margin_m, holds no target point of any of the scene's maps.
  int empty_grasp_negatives = 0;
  double empty_grasp_margin_m = 0.01;
};

struct TrainingData {
  std::vector<TrainingScene> scenes;   ///< sorted by seed, duplicates (same seed twice) dropped
  std::vector<std::uint64_t> seeds;   ///< seeds of `scenes`
  std::string hash;                    ///< FNV-1a 64 over the used scene records, in seed order (hex)
  int skipped_error_records = 0;       ///< records with an "error" field
  int sampled_grasps = 0;              ///< grasps of "sampled" records merged into their scenes
  int skipped_sampled_records = 0;     ///< "sampled" records without a scene of the same seed and pose hash
  int skipped_maps = 0;                ///< maps the extraction refused (the reason is the service's)
  int skipped_scenes = 0;              ///< scenes with no usable map or no grasp
  int empty_grasp_negatives = 0;       ///< failures added by add_empty_grasp_negatives
  /// Loaded labels whose fingers' sweep (no margin) holds no target point of any of their scene's
  /// maps, and how many of those are successes: how much the labels already teach of empty grasps.
  int empty_labels = 0, empty_label_successes = 0;

  /// Every (scene, map, grasp) of `split`, in scene, map, grasp order.
  std::vector<TrainingItem> items(Split split) const;
  int grasp_count(Split split) const;
  int success_count(Split split) const;
  int scene_count(Split split) const;
};

/// One scene record into a TrainingScene (maps extracted and indexed with `model`'s cell size).
/// Returns false (and counts the refused maps into *skipped_maps) when no map is usable or the
/// scene has no grasp.
bool scene_from_record(const nlohmann::json& record, const TrainingDataSettings& settings,
                       const inference::GraspEnergyModel& model, TrainingScene* out, int* skipped_maps);

/// Every map's target points of a scene (its maps must be loaded), in the world frame.
Eigen::Matrix3Xd scene_target_points_world(const TrainingScene& scene);

/// Adds up to `count` failures to `scene` (its maps must be loaded): each a labelled grasp of the
/// scene, drawn from a stream of the scene's seed, moved 2-8 cm in a random direction and turned by
/// up to about 0.3 rad, kept when no point of `target` (scene_target_points_world) lies in its
/// fingers' sweep grown by margin_m (at most 20 draws each). Returns how many were added.
int add_empty_grasp_negatives(TrainingScene& scene, const Eigen::Matrix3Xd& target, int count, double margin_m);

/// Reads every shard (read_shard: a half-written last record is dropped), skips headers and records
/// with an "error" field. "sampled" records (agdds_eval_grasp_model --export-labels: the model's own
/// samples, labelled by the trial) add their grasps to the scene of the same seed and pose hash;
/// the training-set hash covers them. Throws std::runtime_error on unreadable shards, and on a
/// scene whose seed is in the held-out range (grasp_dataset::kFirstHeldOutSeed on), whatever
/// the seed ranges asked for.
TrainingData load_training_data(const std::vector<std::string>& shard_paths, const TrainingDataSettings& settings,
                                const inference::GraspEnergyModel& model);

/// "0-10,25-28,40" into inclusive ranges. Throws std::invalid_argument on bad text.
std::vector<std::pair<std::uint64_t, std::uint64_t>> parse_seed_ranges(const std::string& text);
/// The inverse of parse_seed_ranges, with consecutive seeds merged ("0-10,25-28").
std::string format_seed_ranges(const std::vector<std::uint64_t>& sorted_seeds);

/// The shard files (shard_*.zst and sampled_*.zst) of a directory, sorted by name.
std::vector<std::string> list_shards(const std::string& directory);

}  // namespace agdds::grasp_training
