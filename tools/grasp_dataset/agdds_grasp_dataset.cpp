// agdds_grasp_dataset: the training data of the grasp model (docs/grasp_dataset.md). For each scene
// seed of a range: a seeded arm_sim scene (pile of 4-10 objects, packed, or a single object, chosen
// by the seed), five views taken by the simulated arm (the episode's two fixed views, then three
// reachable views from the candidate-view distribution), the 3DGS map fitted by the mapping library
// after views 2, 3, 4 and 5 exactly as the mapping service does, and grasp candidates around the
// target (antipodal, perturbed antipodal, random near the target), each labelled: a geometric
// pre-check first (a hand inside the scene at the pregrasp or grasp pose is a failure without
// physics), else the floating-gripper physics trial; whether the arm could execute it is recorded.
// One zstd-framed JSON record per scene is appended to the shard file; a rerun resumes after the
// last complete scene. Progress with ETA on stderr.

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "agdds/arm_sim/grasp_precheck.hpp"
#include "agdds/arm_sim/grasp_sampling.hpp"
#include "agdds/arm_sim/grasp_trial.hpp"
#include "agdds/arm_sim/scene_generation.hpp"
#include "agdds/mapping/mapping_session.hpp"
#include "agdds/views/candidate_views.hpp"
#include "agdds/arm_sim/arm_world.hpp"
#include "agdds/msg_convert/frame_convert.hpp"
#include "grasp_dataset_io.hpp"

namespace agdds {
namespace {

using nlohmann::json;
using geometry::Pose;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

json pose_json(const Pose& T) {
  const Eigen::Quaterniond q(T.linear());
  const Eigen::Vector3d p = T.translation();
  return json::array({p.x(), p.y(), p.z(), q.w(), q.x(), q.y(), q.z()});
}

struct Settings {
  // Per scene: antipodal candidates are sampled (a pool) and pre-checked; those whose open hand is
  // clear of the scene get the physics trial up to a quota, and some blocked ones are kept as
  // pre-check failures. Perturbed copies of clear antipodal grasps likewise. Random grasps near
  // the target are all kept (most are blocked).
  int antipodal_pool = 256, antipodal = 24, antipodal_blocked = 8;
  int perturbed_tries = 96, perturbed = 16, perturbed_blocked = 8;
  int random = 48;
  double perturb_rotation_rad = 0.25, perturb_translation_m = 0.015;
  double random_margin_m = 0.03;       ///< random grasps within the target's bounding sphere + this
  int candidate_view_tries = 24;       ///< candidate views tried for the three active views
  double store_radius_m = 0.15;        ///< map Gaussians kept within this of the target centre
  int steps_per_view = 1000;
  int threads = 1;
  double opening_margin_m = 0.02;

  json to_json() const {
    return {{"antipodal_pool", antipodal_pool}, {"antipodal", antipodal}, {"antipodal_blocked", antipodal_blocked},
            {"perturbed_tries", perturbed_tries}, {"perturbed", perturbed}, {"perturbed_blocked", perturbed_blocked},
            {"random", random}, {"perturb_rotation_rad", perturb_rotation_rad},
            {"perturb_translation_m", perturb_translation_m}, {"random_margin_m", random_margin_m},
            {"candidate_view_tries", candidate_view_tries}, {"store_radius_m", store_radius_m},
            {"steps_per_view", steps_per_view}, {"opening_margin_m", opening_margin_m}};
  }
};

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
    arm_sim::GraspOutcome outcome = arm_sim::GraspOutcome::kFail;
    std::string arm_reason;
    if (!blocked_reason.empty()) {
      g["by"] = "precheck";
      g["detail"] = blocked_reason;
      arm_reason = "hand blocked: " + blocked_reason;
    } else {
      const arm_sim::GraspTrialResult r = arm_sim::run_floating_grasp_trial(scene_, robot_, c.grasp, trial_);
      outcome = r.outcome;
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
json label_grasps(const arm_sim::Scene& scene, std::uint64_t seed, const Settings& s, Labeller& labeller) {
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

json run_scene(std::uint64_t seed, const Settings& s, const robot::RobotDescription& robot, arm_sim::ArmWorld& world) {
  const auto t_scene = Clock::now();
  const grasp_dataset::SceneChoice choice = grasp_dataset::scene_choice(seed);
  arm_sim::SceneOptions so;
  so.object_count = choice.objects;
  arm_sim::SettleReport settle;
  arm_sim::Scene scene = choice.kind == "packed" ? arm_sim::generate_packed_scene(seed, so, &settle)
                                                 : arm_sim::generate_pile_scene(seed, so, &settle);
  if (choice.kind == "single") scene.kind = "single";
  if (scene.objects.empty() || scene.target_id < 0) throw std::runtime_error("the generated scene is empty");
  world.set_scene(scene);
  const auto& target = scene.object(scene.target_id);
  const Eigen::Vector3d centre = target.world_T_object * target.model.bounds_centre_m;
  json rec = {{"type", "scene"}, {"seed", seed}, {"split", grasp_dataset::split_of(seed)}, {"kind", scene.kind}, {"objects", scene.objects.size()},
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
    const grasp_dataset::MapPoints points = grasp_dataset::select_map_points(version->map, centre, s.store_radius_m);
    int target_points = 0;
    for (float p : points.target_prob) target_points += p > 0.5f;
    maps.push_back({{"views", v + 1}, {"version", version->version}, {"gaussians", version->map.size()},
                    {"final_loss", version->final_loss}, {"train_s", seconds_since(t)},
                    {"stored", points.offsets_m.cols()}, {"stored_target", target_points},
                    {"points", grasp_dataset::encode_map_points(points)}});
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

std::string format_duration(double s) {
  char buf[32];
  if (s >= 3600) std::snprintf(buf, sizeof(buf), "%dh%02dm", static_cast<int>(s / 3600), static_cast<int>(s / 60) % 60);
  else std::snprintf(buf, sizeof(buf), "%dm%02ds", static_cast<int>(s / 60), static_cast<int>(s) % 60);
  return buf;
}

int run(int argc, char** argv) {
  CLI::App app{"Grasp-model training data: seeded scenes, maps after 2-5 views, labelled grasps (zstd JSON records)"};
  std::string seeds = "0:10", out_dir = "data/grasp_dataset", out_file;
  Settings s;
  bool quick = false, list = false;
  app.add_option("--seeds", seeds, "scene seeds FIRST:END (END excluded); one shard file per range");
  app.add_option("--out-dir", out_dir, "folder of the shard files (created)");
  app.add_option("--out", out_file, "shard file (default: OUT_DIR/shard_FIRST_END.zst)");
  app.add_option("--antipodal", s.antipodal, "clear antipodal candidates labelled by physics per scene")
      ->check(CLI::Range(0, 10000));
  app.add_option("--perturbed", s.perturbed, "clear perturbed candidates labelled by physics per scene")
      ->check(CLI::Range(0, 10000));
  app.add_option("--random", s.random, "random candidates near the target per scene")->check(CLI::Range(0, 10000));
  app.add_option("--steps-per-view", s.steps_per_view, "mapping steps after each view (the service's 1000)")
      ->check(CLI::Range(0, 100000));
  app.add_option("--threads", s.threads, "mapping threads (results do not depend on it)")->check(CLI::Range(1, 64));
  app.add_flag("--list", list, "print each seed's scene kind, object count and split, and exit");
  app.add_flag("--quick", quick, "tests: 50 mapping steps, up to 4 + 2 antipodal, 4 + 2 perturbed, 4 random candidates (unless given)");
  CLI11_PARSE(app, argc, argv);
  if (quick) {  // smaller defaults; options given explicitly still win
    if (!app.count("--steps-per-view")) s.steps_per_view = 50;
    if (!app.count("--antipodal")) s.antipodal = 4;
    if (!app.count("--perturbed")) s.perturbed = 4;
    if (!app.count("--random")) s.random = 4;
    s.antipodal_pool = 64, s.antipodal_blocked = 2, s.perturbed_tries = 16, s.perturbed_blocked = 2;
  }
  std::uint64_t first = 0, end = 0;
  if (std::sscanf(seeds.c_str(), "%lu:%lu", &first, &end) != 2 || end <= first)
    throw std::runtime_error("--seeds must be FIRST:END with END > FIRST, e.g. 0:10");
  if (list) {
    for (std::uint64_t seed = first; seed < end; ++seed) {
      const grasp_dataset::SceneChoice c = grasp_dataset::scene_choice(seed);
      std::printf("%llu %s %d %s\n", (unsigned long long)seed, c.kind.c_str(), c.objects, grasp_dataset::split_of(seed));
    }
    return 0;
  }
  if (out_file.empty()) {
    std::filesystem::create_directories(out_dir);
    char name[64];
    std::snprintf(name, sizeof(name), "shard_%06lu_%06lu.zst", first, end);
    out_file = out_dir + "/" + name;
  } else if (!std::filesystem::path(out_file).parent_path().empty()) {
    std::filesystem::create_directories(std::filesystem::path(out_file).parent_path());
  }

  const json header = {{"type", "header"}, {"tool", "agdds_grasp_dataset"}, {"format", 1},
                       {"seeds", {first, end}}, {"settings", s.to_json()}};
  std::set<std::uint64_t> done;
  if (std::filesystem::exists(out_file) && std::filesystem::file_size(out_file) > 0) {
    const auto records = grasp_dataset::read_shard(out_file, true);
    if (records.empty() || records[0] != header)
      throw std::runtime_error(out_file + " was written with other seeds or settings (header there: " +
                               (records.empty() ? std::string("none") : records[0].dump()) + ", here: " + header.dump() +
                               "); choose another --out");
    for (std::size_t i = 1; i < records.size(); ++i) done.insert(records[i].at("seed").get<std::uint64_t>());
    std::fprintf(stderr, "resuming %s: %zu of %lu scenes done\n", out_file.c_str(), done.size(), end - first);
  }
  if (!std::filesystem::exists(out_file) || std::filesystem::file_size(out_file) == 0)
    grasp_dataset::append_record(out_file, header);

  arm_sim::WorldConfig wc;
  wc.urdf_path = std::string(AGDDS_ARM_SIM_MODELS_DIR) + "/panda_like.urdf";
  arm_sim::ArmWorld world(wc);
  const robot::RobotDescription robot = robot::parse_urdf_file(wc.urdf_path);
  const auto t0 = Clock::now();
  int ran = 0;
  const int todo = static_cast<int>(end - first - done.size());
  for (std::uint64_t seed = first; seed < end; ++seed) {
    if (done.count(seed)) continue;
    std::fprintf(stderr, "scene %d/%d (seed %llu)\n", ran + 1, todo, (unsigned long long)seed);
    json rec;
    try {
      rec = run_scene(seed, s, robot, world);
    } catch (const std::exception& e) {
      // Recorded so the seed is not retried forever; training skips such records.
      rec = {{"type", "scene"}, {"seed", seed}, {"error", e.what()}};
      std::fprintf(stderr, "  seed %llu skipped: %s\n", (unsigned long long)seed, e.what());
    }
    grasp_dataset::append_record(out_file, rec);
    ++ran;
    const double elapsed = seconds_since(t0);
    std::fprintf(stderr, "scene %d/%d done: %s elapsed, ETA %s\n", ran, todo, format_duration(elapsed).c_str(),
                 format_duration(elapsed / ran * (todo - ran)).c_str());
  }
  std::printf("%s: %d scenes added (%zu before), %.0f s\n", out_file.c_str(), ran, done.size(), seconds_since(t0));
  return 0;
}

}  // namespace
}  // namespace agdds

int main(int argc, char** argv) {
  try {
    return agdds::run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "agdds_grasp_dataset: %s\n", e.what());
    return 1;
  }
}
