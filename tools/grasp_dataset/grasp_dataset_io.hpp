#pragma once
// The grasp dataset on disk (docs/grasp_dataset.md): shard files of JSON records, each record one
// independent zstd frame appended to the file, so a shard is readable (zstdcat | jq) and
// committable at any moment, and an interrupted run loses at most the record being written.
// The first record of a shard is its header (tool settings); then one record per scene.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "agdds/geometry/se3.hpp"
#include "agdds/inference/map_point_set.hpp"
#include "agdds/splat/gaussian_map.hpp"

namespace agdds::grasp_dataset {

/// Which scene a seed makes: 70 % piles of 4-10 objects, 20 % packed (4-8), 10 % single objects
/// (kind "pile", "packed" or "single"; a single object is a pile of one).
struct SceneChoice {
  std::string kind;
  int objects = 1;
};
SceneChoice scene_choice(std::uint64_t seed);

/// Seeds from here on are never generated into the training dataset (docs/grasp_dataset.md):
/// evaluation and benchmark runs use them for piles that no model has trained on.
constexpr std::uint64_t kFirstHeldOutSeed = 1000000;

/// The split a scene seed belongs to, by its last digit: 0-7 "train", 8 "validation", 9 "test".
const char* split_of(std::uint64_t seed);

/// Reads every complete record of a shard. A truncated or corrupt last frame (the writer was
/// killed) is dropped; with `repair` the file is cut back to the last complete frame so appending
/// stays valid. Throws std::runtime_error when a frame in the middle is corrupt or not JSON.
std::vector<nlohmann::json> read_shard(const std::string& path, bool repair = false);

/// The shard files of `paths`: each a file, or a folder whose *.zst files are taken sorted by
/// name. Throws std::runtime_error for a path that does not exist.
std::vector<std::string> shard_files(const std::vector<std::string>& paths);

/// Appends one record (one zstd frame) and flushes it to the file.
void append_record(const std::string& path, const nlohmann::json& record);

/// The Gaussians of a map that the grasp model may see, stored compactly: every Gaussian with
/// opacity > min_opacity whose mean lies within radius_m of `origin_world`; positions relative to
/// the origin quantised to 0.1 mm (int16), target probability and opacity to 1/255 (uint8).
struct MapPoints {
  Eigen::Vector3d origin_world = Eigen::Vector3d::Zero();
  Eigen::Matrix3Xf offsets_m;          ///< position - origin, one column per Gaussian
  std::vector<float> target_prob;      ///< sigmoid(target logit)
  std::vector<float> opacity;          ///< sigmoid(opacity logit)
};

MapPoints select_map_points(const splat::GaussianMap& map, const Eigen::Vector3d& origin_world, double radius_m,
                            double min_opacity = 0.2);
/// {"origin", "count", "xyz_int16_base64", "target_u8_base64", "opacity_u8_base64"}.
nlohmann::json encode_map_points(const MapPoints& points);
/// The inverse of encode_map_points (values quantised). Throws std::runtime_error on bad data.
MapPoints decode_map_points(const nlohmann::json& j);

/// The GaussianMap a stored map stands for, as training and evaluation see it: means = origin +
/// offsets (in double, then float), opacity_logits = logit(opacity), target_logits =
/// logit(target_prob), both probabilities clamped to [clamp, 1 - clamp]; log_scales log(2 mm) and
/// colours 0 (the extraction ignores both).
splat::GaussianMap gaussian_map_from_stored_map(const MapPoints& stored, double probability_clamp = 1e-4);

/// The grasp model's ScenePoints of a stored map: inference::extract_map_points with `settings` on
/// gaussian_map_from_stored_map(stored, probability_clamp). The one conversion for training and
/// evaluation. A Failure with the reason when the map cannot condition the model.
Expected<inference::MapPointSet> scene_points_from_stored_map(const MapPoints& stored,
                                                              const inference::MapPointSettings& settings = {},
                                                              double probability_clamp = 1e-4);

/// Pose as stored in records: [x, y, z, qw, qx, qy, qz].
nlohmann::json pose_json(const geometry::Pose& pose);
/// The inverse of pose_json (quaternion normalised). Throws nlohmann::json::exception on bad data.
geometry::Pose pose_from_json(const nlohmann::json& j);

}  // namespace agdds::grasp_dataset
