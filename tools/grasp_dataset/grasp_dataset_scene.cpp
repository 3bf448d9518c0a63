#include "grasp_dataset_scene.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>

#include "agdds/arm_sim/grasp_precheck.hpp"
#include "agdds/arm_sim/grasp_sampling.hpp"
#include "agdds/arm_sim/grasp_trial.hpp"
#include "agdds/arm_sim/scene_generation.hpp"
#include "agdds/mapping/mapping_session.hpp"
#include "agdds/views/candidate_views.hpp"
#include "agdds/msg_convert/frame_convert.hpp"

namespace agdds::grasp_dataset {

using nlohmann::json;
using geometry::Pose;

arm_sim::Scene generate_dataset_scene(std::uint64_t seed, arm_sim::SettleReport* settle) {
  const SceneChoice choice = scene_choice(seed);
  arm_sim::SceneOptions so;
  so.object_count = choice.objects;
  so.cache_dir = arm_sim::default_scene_cache_dir();
  arm_sim::SettleReport local;
  if (!settle) settle = &local;
  arm_sim::Scene scene = choice.kind == "packed" ? arm_sim::generate_packed_scene(seed, so, settle)
                                                 : arm_sim::generate_pile_scene(seed, so, settle);
  if (!settle->cache_problem.empty()) std::fprintf(stderr, "settled-scene cache: %s\n", settle->cache_problem.c_str());
  if (choice.kind == "single") scene.kind = "single";
  if (scene.objects.empty() || scene.target_id < 0) throw std::runtime_error("the generated scene is empty");
  return scene;
}

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

struct Candidate {
  std::string source;
  arm_sim::GraspCandidate grasp;
  double width_m = 0;  ///< antipodal width (0 for random grasps)
};

/// Labels candidates: the pre-check, then the physics trial for clear ones; records arm executability.
class Labeller {
 public:
  Labeller(const arm_sim::Scene& scene, const robot::RobotDescription& robot, const arm_sim::ArmWorld& world)
      : scene_(scene), robot_(robot), world_(world), precheck_(scene, robot, trial_) {}

  /// "" when the open hand is clear at the pregrasp and the grasp pose.
  std::string blocked(const Candidate& c) const { return precheck_.check(c.grasp); }

  /// The label record; `blocked_reason` from blocked() (physics runs only when it is empty).
  json label(const Candidate& c, const std::string& blocked_reason) {
    json g = {{"source", c.source}, {"world_T_tcp", pose_json(c.grasp.world_T_tcp)}, {"opening_m", c.grasp.opening_m},
              {"width_m", c.width_m}};
    const arm_sim::GraspLabel label = arm_sim::label_checked_grasp(scene_, robot_, trial_, c.grasp, blocked_reason);
    const arm_sim::GraspOutcome outcome = label.outcome;
    std::string arm_reason;
    if (!label.trial) {
      g["by"] = "precheck";
      g["detail"] = label.blocked;
      arm_reason = "hand blocked: " + label.blocked;
    } else {
      const arm_sim::GraspTrialResult& r = *label.trial;
      ++physics;
      g["by"] = "physics";
      g["detail"] = r.detail;
      g["fingers_on_target"] = r.fingers_on_target;
      g["closed_width_m"] = r.closed_width_m;
      g["target_lift_m"] = r.target_lift_m;
      g["cpu_s"] = r.cpu_s;
      const auto arm_plan = world_.plan_grasp(c.grasp, trial_.lift_m);
      if (arm_plan) ++executable;
      else arm_reason = arm_plan.failure().reason;
    }
    g["outcome"] = arm_sim::outcome_name(outcome);
    g["arm_executable"] = arm_reason.empty();
    g["arm_reason"] = arm_reason;
    ++counts[static_cast<int>(outcome)];
    return g;
  }

  int counts[3] = {0, 0, 0}, physics = 0, executable = 0;

 private:
  const arm_sim::Scene& scene_;
  const robot::RobotDescription& robot_;
  const arm_sim::ArmWorld& world_;
  const arm_sim::GraspTrialOptions trial_;
  const arm_sim::HandClearanceCheck precheck_;
};

/// Every candidate of the scene, labelled, in a fixed order (antipodal, perturbed, random).
json label_grasps(const arm_sim::Scene& scene, std::uint64_t seed, const SceneSettings& s, Labeller& labeller) {
  json out = json::array();
  arm_sim::GraspSamplingOptions so;
  so.count = std::max(s.antipodal_pool, 1);
  so.seed = seed;
  const auto antipodal = arm_sim::sample_antipodal_grasps(scene, scene.target_id, so);
  // Takes candidates in order: clear ones get physics up to `clear_quota`, blocked ones are kept up
  // to `blocked_quota`; returns the clear ones.
  auto take = [&](const std::vector<Candidate>& pool, int clear_quota, int blocked_quota) {
    std::vector<Candidate> clear;
    int blocked = 0;
    for (const Candidate& c : pool) {
      if (static_cast<int>(clear.size()) >= clear_quota && blocked >= blocked_quota) break;
      const std::string why = labeller.blocked(c);
      if (why.empty() && static_cast<int>(clear.size()) < clear_quota) {
        out.push_back(labeller.label(c, why));
        clear.push_back(c);
      } else if (!why.empty() && blocked < blocked_quota) {
        out.push_back(labeller.label(c, why));
        ++blocked;
      }
    }
    return clear;
  };
  std::vector<Candidate> pool;
  for (const auto& a : antipodal)
    pool.push_back({"antipodal", {a.world_T_tcp, arm_sim::preshape_opening(a.width_m, s.opening_margin_m)}, a.width_m});
  std::vector<Candidate> clear = take(pool, s.antipodal, s.antipodal_blocked);

  std::mt19937_64 rng(seed * 1000003u + 7);
  std::normal_distribution<double> n01(0, 1);
  auto gaussian3 = [&] { return Eigen::Vector3d(n01(rng), n01(rng), n01(rng)); };
  const std::vector<Candidate>& bases = clear.empty() ? pool : clear;
  pool.clear();
  for (int i = 0; i < s.perturbed_tries && !bases.empty(); ++i) {
    Candidate c = bases[i % bases.size()];
    c.source = "perturbed";
    c.grasp.world_T_tcp.linear() = geometry::so3_exp(s.perturb_rotation_rad * gaussian3()) * c.grasp.world_T_tcp.linear();
    c.grasp.world_T_tcp.translation() += s.perturb_translation_m * gaussian3();
    pool.push_back(c);
  }
  take(pool, s.perturbed, s.perturbed_blocked);

  const auto& target = scene.object(scene.target_id);
  const Eigen::Vector3d centre = target.world_T_object * target.model.bounds_centre_m;
  const double radius = target.model.bounding_radius_m + s.random_margin_m;
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < s.random; ++i) {
    Eigen::Vector3d p;
    do p = Eigen::Vector3d(u(rng), u(rng), u(rng));
    while (p.squaredNorm() > 1);
    Eigen::Quaterniond q(n01(rng), n01(rng), n01(rng), n01(rng));  // uniform on SO(3)
    q.normalize();
    const Candidate c{"random", {geometry::make_pose(centre + radius * p, q), 2 * arm_sim::kFingerStrokeM}, 0.0};
    out.push_back(labeller.label(c, labeller.blocked(c)));
  }
  return out;
}

mapping::TrainingFrame training_frame(const arm_sim::RgbdFrame& f, const camera::PinholeCamera& cam, const Pose& pose) {
  return msg_convert::to_training_frame(msg_convert::to_frame_msg(f, cam, pose)).value();  // throws with the reason
}

}  // namespace

json generate_scene_record(std::uint64_t seed, const SceneSettings& s, const robot::RobotDescription& robot, arm_sim::ArmWorld& world) {
  const auto t_scene = Clock::now();
  arm_sim::SettleReport settle;
  arm_sim::Scene scene = generate_dataset_scene(seed, &settle);
  world.set_scene(scene);
  const auto& target = scene.object(scene.target_id);
  const Eigen::Vector3d centre = target.world_T_object * target.model.bounds_centre_m;
  json rec = {{"type", "scene"}, {"seed", seed}, {"split", split_of(seed)}, {"kind", scene.kind}, {"objects", scene.objects.size()},
              {"target_id", scene.target_id}, {"target_family", arm_sim::family_name(target.model.family)},
              {"pose_hash", std::to_string(scene.pose_hash())},
              {"target_centre", {centre.x(), centre.y(), centre.z()}}, {"settle_cpu_s", settle.cpu_s}};
  std::fprintf(stderr, "  seed %llu: %s of %zu objects, target %s, settled in %.1f s CPU\n", (unsigned long long)seed,
               scene.kind.c_str(), scene.objects.size(), arm_sim::family_name(target.model.family), settle.cpu_s);

  // Views: the episode's fixed views, then reachable candidates.
  const auto t_views = Clock::now();
  std::vector<Pose> wanted = views::episode_fixed_views(centre, 2, 0.40, 35 * M_PI / 180);
  std::mt19937 view_rng(static_cast<std::uint32_t>(seed));
  const auto candidates = views::sample_candidate_views(centre, s.candidate_view_tries, view_rng);
  std::vector<mapping::TrainingFrame> frames;
  json views = json::array();
  int tried = 0;
  for (std::size_t k = 0; k < wanted.size() + candidates.size() && frames.size() < 5; ++k) {
    const bool fixed = k < wanted.size();
    const Pose pose = fixed ? wanted[k] : candidates[k - wanted.size()];
    ++tried;
    const arm_sim::CameraMoveResult r = world.move_camera(pose, true).value();
    if (!r.reached) {
      if (fixed) std::fprintf(stderr, "  fixed view %zu not reached: %s\n", k + 1, r.reason.c_str());
      continue;
    }
    int target_px = 0;
    for (auto m : r.frame->target_mask) target_px += m != 0;
    views.push_back({{"fixed", fixed}, {"world_T_camera", pose_json(r.achieved_world_T_camera)},
                     {"target_pixels", target_px}, {"motion_time_s", r.motion_time_s}});
    frames.push_back(training_frame(*r.frame, world.camera(), r.achieved_world_T_camera));
  }
  rec["views"] = views;
  rec["view_poses_tried"] = tried;
  rec["views_cpu_s"] = seconds_since(t_views);
  if (frames.size() < 2) throw std::runtime_error("fewer than 2 views reached");

  // Maps after views 2..5, as the mapping service fits them.
  const auto t_maps = Clock::now();
  mapping::MappingSettings ms;
  ms.steps_per_view = s.steps_per_view;
  ms.trainer.thread_count = s.threads;
  mapping::MappingSession session("dataset-" + std::to_string(seed), ms);
  json maps = json::array();
  for (std::size_t v = 0; v < frames.size(); ++v) {
    const std::string why = session.add_view(static_cast<std::uint32_t>(v), frames[v]);
    if (!why.empty()) throw std::runtime_error("view " + std::to_string(v) + " refused by mapping: " + why);
    if (!session.ready_to_train()) continue;
    const auto t = Clock::now();
    const auto version = session.train();
    const MapPoints points = select_map_points(version->map, centre, s.store_radius_m);
    int target_points = 0;
    for (float p : points.target_prob) target_points += p > 0.5f;
    maps.push_back({{"views", v + 1}, {"version", version->version}, {"gaussians", version->map.size()},
                    {"final_loss", version->final_loss}, {"train_s", seconds_since(t)},
                    {"stored", points.offsets_m.cols()}, {"stored_target", target_points},
                    {"points", encode_map_points(points)}});
    std::fprintf(stderr, "  map after %zu views: %d Gaussians, loss %.4f, %ld stored (%d target), %.1f s\n", v + 1,
                 version->map.size(), version->final_loss, static_cast<long>(points.offsets_m.cols()), target_points,
                 seconds_since(t));
  }
  rec["maps"] = maps;
  rec["mapping_cpu_s"] = seconds_since(t_maps);

  // Grasp labels.
  const auto t_labels = Clock::now();
  Labeller labeller(scene, robot, world);
  rec["grasps"] = label_grasps(scene, seed, s, labeller);
  rec["labels_cpu_s"] = seconds_since(t_labels);
  std::fprintf(stderr, "  %zu grasps: %d success, %d drop, %d fail; %d by physics (%d executable by the arm), %zu by the "
               "pre-check; labels %.0f s\n", rec["grasps"].size(), labeller.counts[0], labeller.counts[1], labeller.counts[2],
               labeller.physics, labeller.executable, rec["grasps"].size() - labeller.physics, seconds_since(t_labels));
  rec["scene_s"] = seconds_since(t_scene);
  return rec;
}


}  // namespace agdds::grasp_dataset
