#pragma once
// One active-grasp episode over DDS, as phases (docs/method.md section 6):
//   scene     reset the seeded scene in arm_sim
//   fixed     the fixed views (captured, then mapped)
//   active    per active step: grasps with the entropy gradient (activegrasp only), the next view
//             from view_selection, the move and capture, the map of every view so far
//   execute   the execution grasps, the best ones (by p_S) sent to arm_sim, which runs the first
//             the arm can reach
// A phase that cannot finish (a service missing, timing out or refusing) ends the episode with
// that reason; the record says how far it got. Pictures and the report: episode_report.hpp.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "episode_services.hpp"

namespace agdds::orchestrator {

struct EpisodeOptions {
  std::string episode_id = "episode-0";
  std::string scene_kind = "pile";  ///< pile, packed, single
  std::uint32_t seed = 0;
  std::uint32_t num_objects = 10;
  std::string method = "activegrasp";  ///< activegrasp, fisherrf, breyer, random, fixed
  int fixed_views = 2;                 ///< reference setting 2
  int active_views = 2;                ///< reference setting 2 (none for the fixed method)
  double view_radius_m = 0.40;         ///< of the fixed views
  double view_polar_deg = 35.0;
  std::uint32_t candidates = 192;      ///< candidate views per active step
  double lambda = 1e-4;                ///< prior precision of the view score
  std::uint32_t ig_grasps = 512, ig_steps = 100, ig_fit_steps = 50;        ///< grasps for the entropy gradient
  std::uint32_t exec_grasps = 1024, exec_steps = 70, exec_fit_steps = 50;  ///< grasps for execution
  std::uint32_t execute_top = 64;      ///< execution candidates sent to arm_sim, best p_S first
  /// Grasps whose predicted width (the extent of the map's target points between the fingers) is
  /// below this are not sent to arm_sim: they close on (almost) nothing of the target. 0: all sent.
  double min_grasp_width_m = 0;
  int view_retries = 3;                ///< next-best candidates tried when arm_sim cannot reach the best
  std::string out_dir;                 ///< report and pictures; empty: none written
};

/// Wall seconds per module, and the simulated seconds of arm motion.
struct ModuleTimes {
  double scene_reset_s = 0;
  double camera_moves_s = 0;      ///< wall time of the moves and captures
  double arm_motion_sim_s = 0;    ///< simulated: camera moves, transit to the pregrasp, the grasp
  double mapping_s = 0;           ///< waiting for the maps (training)
  double inference_s = 0;         ///< grasp sampling calls (with the entropy gradient)
  double view_selection_s = 0;
  double execution_s = 0;         ///< the grasp execution call
  double total_s = 0;
  nlohmann::json to_json() const;
};

struct EpisodeRecord {
  EpisodeOptions options;
  bool completed = false;          ///< reached the grasp outcome
  std::string failed_phase;        ///< when not completed: scene, fixed, active, execute
  std::string failure;             ///< and why
  bool interrupted = false;        ///< not completed because SIGINT/SIGTERM arrived (failure says where)
  std::optional<msg::GraspOutcome> outcome;
  std::vector<std::uint32_t> view_ids;
  double mean_entropy_final = 0;   ///< eta of the execution grasps' map (mean binary entropy of p_S)
  std::string grasp_model;         ///< training-set hash of inference's weights (GraspSet::grasp_model)
  ModuleTimes times;
  nlohmann::json report;           ///< everything the report shows (episode_report.hpp writes it)
};

/// "success", "drop", "fail", "invalid".
const char* outcome_name(msg::GraspOutcomeKind kind);

/// Runs the episode, printing progress lines and publishing them on the episode progress topic;
/// writes pictures into options.out_dir as it goes.
EpisodeRecord run_episode(EpisodeServices& services, const EpisodeOptions& options);

/// The execution candidates: the best `top` of `grasps` (sorted best p_S first) whose width_m is
/// at least min_width_m, in that order; *too_narrow counts the grasps passed over on the way.
std::vector<msg::Grasp> grasps_to_execute(const std::vector<msg::Grasp>& grasps, std::uint32_t top, double min_width_m,
                                          int* too_narrow);

/// The EpisodeResult message of a record.
msg::EpisodeResult to_result_msg(const EpisodeRecord& record);

}  // namespace agdds::orchestrator
