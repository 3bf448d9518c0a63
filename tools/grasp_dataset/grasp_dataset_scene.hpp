#pragma once
// One scene of the grasp dataset (docs/grasp_dataset.md), generated from its seed: the arm_sim
// scene chosen by scene_choice(seed), five views taken by the simulated arm (the episode's two fixed
// views, then reachable candidates), the maps fitted by the mapping library after views 2-5 as the
// mapping service does, and the labelled grasp candidates. Shared by agdds_grasp_dataset (which
// writes the record to a shard) and agdds_eval_grasp_model (extra held-out seeds on the fly), so
// both produce the same record for a seed.

#include <cstdint>
#include <nlohmann/json.hpp>

#include "agdds/arm_sim/scene.hpp"
#include "agdds/arm_sim/scene_generation.hpp"
#include "agdds/robot/robot_description.hpp"
#include "agdds/arm_sim/arm_world.hpp"
#include "grasp_dataset_io.hpp"

namespace agdds::grasp_dataset {

using nlohmann::json;

struct SceneSettings {
  // Per scene: antipodal candidates are sampled (a pool) and pre-checked; those whose open hand is
  // clear of the scene get the physics trial up to a quota, and some blocked ones are kept as
  // pre-check failures. Perturbed copies of clear antipodal grasps likewise. Random grasps near
  // the target are all kept (most are blocked).
  // Quotas raised from 24 / 16 after seed 124 (shards 0-124 keep theirs: a resumed shard runs with
  // its header's settings), so that 200 scenes reach the physics-label target.
  int antipodal_pool = 256, antipodal = 40, antipodal_blocked = 8;
  int perturbed_tries = 96, perturbed = 28, perturbed_blocked = 8;
  int random = 48;
  double perturb_rotation_rad = 0.25, perturb_translation_m = 0.015;
  double random_margin_m = 0.03;       ///< random grasps within the target's bounding sphere + this
  int candidate_view_tries = 24;       ///< candidate views tried for the three active views
  double store_radius_m = 0.15;        ///< map Gaussians kept within this of the target centre
  int steps_per_view = 1000;
  int threads = 1;
  double opening_margin_m = 0.02;

  nlohmann::json to_json() const {
    return {{"antipodal_pool", antipodal_pool}, {"antipodal", antipodal}, {"antipodal_blocked", antipodal_blocked},
            {"perturbed_tries", perturbed_tries}, {"perturbed", perturbed}, {"perturbed_blocked", perturbed_blocked},
            {"random", random}, {"perturb_rotation_rad", perturb_rotation_rad},
            {"perturb_translation_m", perturb_translation_m}, {"random_margin_m", random_margin_m},
            {"candidate_view_tries", candidate_view_tries}, {"store_radius_m", store_radius_m},
            {"steps_per_view", steps_per_view}, {"opening_margin_m", opening_margin_m}};
  }
  /// The inverse of to_json (a shard header's settings); throws nlohmann::json errors on a missing field.
  static SceneSettings from_json(const nlohmann::json& j) {
    SceneSettings s;
    j.at("antipodal_pool").get_to(s.antipodal_pool), j.at("antipodal").get_to(s.antipodal);
    j.at("antipodal_blocked").get_to(s.antipodal_blocked), j.at("perturbed_tries").get_to(s.perturbed_tries);
    j.at("perturbed").get_to(s.perturbed), j.at("perturbed_blocked").get_to(s.perturbed_blocked);
    j.at("random").get_to(s.random), j.at("perturb_rotation_rad").get_to(s.perturb_rotation_rad);
    j.at("perturb_translation_m").get_to(s.perturb_translation_m), j.at("random_margin_m").get_to(s.random_margin_m);
    j.at("candidate_view_tries").get_to(s.candidate_view_tries), j.at("store_radius_m").get_to(s.store_radius_m);
    j.at("steps_per_view").get_to(s.steps_per_view), j.at("opening_margin_m").get_to(s.opening_margin_m);
    return s;
  }
};

/// The seed's arm_sim scene (scene_choice(seed): pile, packed or single object), settled.
/// Throws std::runtime_error when the generated scene is empty.
arm_sim::Scene generate_dataset_scene(std::uint64_t seed, arm_sim::SettleReport* settle = nullptr);

/// The seed's whole record ({"type": "scene", "seed", "split", ..., "views", "maps", "grasps"}):
/// scene, views by `world` (its scene is replaced), maps, labels. Progress lines on stderr.
/// Throws std::runtime_error when fewer than 2 views are reached or mapping refuses a view.
json generate_scene_record(std::uint64_t seed, const SceneSettings& settings, const robot::RobotDescription& robot,
                           arm_sim::ArmWorld& world);

}  // namespace agdds::grasp_dataset
