// agdds_grasp_agreement: the same sampled grasps executed two ways, by the floating gripper (the
// labels' ground truth) and by the whole arm as arm_sim executes them (ArmWorld::execute_grasp:
// IK plan, collision-checked transit, joint-controlled grasp in contact physics). Reports outcome
// agreement (confusion matrix), trial rates and the arm execution's real-time factor.
// One JSON line per grasp (resumable: --resume skips the grasps already in the file).

#include "agdds/cli/cli.hpp"
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "agdds/arm_sim/grasp_sampling.hpp"
#include "agdds/arm_sim/grasp_trial.hpp"
#include "agdds/arm_sim/scene_rendering.hpp"
#include "agdds/image_io/image_io.hpp"
#include "agdds/arm_sim/arm_world.hpp"

using namespace agdds;
using geometry::Pose;
using nlohmann::json;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The arm at the pregrasp, at the grasp, after the lift and hold; then the floating hand's end
// state. Seen from across the table (the robot's far side), 20 degrees above the grasp.
void write_picture(const std::string& path, const arm_sim::ArmWorld& world, const arm_sim::RobotAppearance& looks,
                   const arm_sim::HandAppearance& hand, const arm_sim::GraspCandidate& grasp,
                   const arm_sim::GraspExecution& arm, const arm_sim::GraspTrialResult& floating) {
  const arm_sim::Scene& scene = *world.scene();
  const auto cam = camera::PinholeCamera::from_horizontal_fov(400, 300, 70.0 * M_PI / 180.0);
  const Eigen::Vector3d look = grasp.world_T_tcp.translation() + Eigen::Vector3d(0, 0, 0.12);
  const Pose view = geometry::look_at(look + 0.75 * Eigen::Vector3d(std::cos(0.35), 0.0, std::sin(0.35)), look);
  auto render = [&](const arm_sim::Scene& s, const Eigen::VectorXd& q, const std::vector<arm_sim::RenderItem>& extra) {
    arm_sim::SceneRenderOptions o;
    if (q.size() > 0) {
      o.robot = &looks;
      o.robot_q = q;
    }
    o.extra_items = extra;
    o.robot_opacity = 0.45f;  // the fingers and the target show through the hand
    const arm_sim::RgbdFrame f = arm_sim::render_scene(s, cam, view, o);
    return image_io::RgbImage{f.width, f.height, f.rgb};
  };
  const Eigen::VectorXd none;
  image_io::write_png(
      path, image_io::hstack({render(scene, arm.plan.q_pregrasp, {}), render(scene, arm.plan.approach.waypoints().back(), {}),
                              render(arm_sim::scene_after_trial(scene, arm.trial), arm.trial.final_q, {}),
                              render(arm_sim::scene_after_trial(scene, floating), none,
                                     hand.items(floating.final_world_T_hand, {floating.final_finger_q_m[0], floating.final_finger_q_m[1]}))},
                             {"arm: pregrasp", "arm: grasp", std::string("arm after: ") + arm_sim::outcome_name(arm.trial.outcome),
                              std::string("floating after: ") + arm_sim::outcome_name(floating.outcome)}));
}

}  // namespace

int main(int argc, char** argv) {
  agdds::cli::App app{"floating-gripper vs full-arm grasp execution on the same grasps"};
  std::string kind = "pile", out_path = "grasp_agreement.jsonl";
  int first_seed = 1, seeds = 5, objects = 10, grasps_per_scene = 8;
  bool resume = false;
  std::string pictures_dir;
  int picture_count = 4;
  app.add_option("--kind", kind, "pile | packed | single")->check(agdds::cli::IsMember({"pile", "packed", "single"}));
  app.add_option("--first-seed", first_seed);
  app.add_option("--seeds", seeds, "scenes: seeds first-seed .. first-seed + seeds - 1")->check(agdds::cli::PositiveNumber);
  app.add_option("--objects", objects)->check(agdds::cli::PositiveNumber);
  app.add_option("--grasps", grasps_per_scene, "sampled grasps on each scene's target")->check(agdds::cli::PositiveNumber);
  app.add_option("--out", out_path, "JSON Lines, one grasp per line");
  app.add_flag("--resume", resume, "keep the grasps already in --out and run the missing ones");
  app.add_option("--pictures", pictures_dir, "folder for PNGs of executed grasps (arm pregrasp | grasp | after | floating after)");
  app.add_option("--picture-count", picture_count, "PNGs of the first N grasps the arm executed in this run");
  AGDDS_CLI_PARSE(app, argc, argv);
  if (!pictures_dir.empty()) std::filesystem::create_directories(pictures_dir);

  std::set<std::pair<int, int>> done;
  std::vector<json> rows;
  if (resume) {
    std::ifstream in(out_path);
    for (std::string line; std::getline(in, line);) {
      try {
        json j = json::parse(line);
        if (j.value("kind", "") != kind) continue;
        done.insert({j.at("seed").get<int>(), j.at("grasp").get<int>()});
        rows.push_back(std::move(j));
      } catch (const std::exception&) {
        // A half-written last line from an interrupted run: run that grasp again.
      }
    }
  } else if (std::ifstream(out_path).good()) {
    std::fprintf(stderr, "%s exists: pass --resume to continue it, or another --out\n", out_path.c_str());
    return 2;
  }
  std::ofstream out(out_path, std::ios::app);

  arm_sim::WorldConfig cfg;
  cfg.urdf_path = std::string(AGDDS_ARM_SIM_MODELS_DIR) + "/panda_like.urdf";
  arm_sim::ArmWorld world(cfg);
  const arm_sim::RobotAppearance looks(world.robot());
  const arm_sim::HandAppearance hand(world.robot().description(), arm_sim::GraspTrialOptions{}.hand_link);
  int pictures = 0;
  const arm_sim::SceneKind scene_kind = kind == "pile"     ? arm_sim::SceneKind::kPile
                                        : kind == "packed" ? arm_sim::SceneKind::kPacked
                                                           : arm_sim::SceneKind::kSingle;
  for (int seed = first_seed; seed < first_seed + seeds; ++seed) {
    bool all_done = true;
    for (int k = 0; k < grasps_per_scene; ++k) all_done = all_done && done.count({seed, k});
    if (all_done) continue;
    const auto t_scene = std::chrono::steady_clock::now();
    const arm_sim::Scene& scene = *world.reset(scene_kind, static_cast<uint32_t>(seed), objects, -1).value();
    std::fprintf(stderr, "[%s seed %d] %zu objects, target %d (%s), settled in %.1f s\n", kind.c_str(), seed,
                 scene.objects.size(), scene.target_id, arm_sim::family_name(scene.object(scene.target_id).model.family),
                 seconds_since(t_scene));
    arm_sim::GraspSamplingOptions so;
    so.count = grasps_per_scene;
    so.seed = static_cast<std::uint64_t>(seed);
    const auto grasps = arm_sim::sample_antipodal_grasps(scene, scene.target_id, so);
    for (int k = 0; k < static_cast<int>(grasps.size()); ++k) {
      if (done.count({seed, k})) continue;
      // Fingers pre-shaped to the sampled width + 2 cm, as arm_sim does for a request's width.
      const arm_sim::GraspCandidate g{grasps[k].world_T_tcp, arm_sim::preshape_opening(grasps[k].width_m)};
      json row = {{"kind", kind}, {"seed", seed}, {"grasp", k}, {"target_family", arm_sim::family_name(scene.object(scene.target_id).model.family)}};
      const arm_sim::GraspTrialResult floating = arm_sim::run_floating_grasp_trial(scene, world.robot().description(), g);
      row["floating"] = {{"outcome", arm_sim::outcome_name(floating.outcome)}, {"final_width_m", floating.final_width_m},
                         {"target_lift_m", floating.target_lift_m}, {"simulated_s", floating.simulated_s}, {"cpu_s", floating.cpu_s}};
      const auto t_arm = std::chrono::steady_clock::now();
      const arm_sim::GraspExecution arm = world.execute_grasp({g}, 0.0).value();
      const double arm_wall = seconds_since(t_arm);
      if (arm.executed_index < 0) {
        row["arm"] = {{"outcome", "invalid"}, {"reason", arm.reason}, {"wall_s", arm_wall}};
      } else {
        row["arm"] = {{"outcome", arm_sim::outcome_name(arm.trial.outcome)}, {"final_width_m", arm.trial.final_width_m},
                      {"target_lift_m", arm.trial.target_lift_m}, {"simulated_s", arm.trial.simulated_s},
                      {"transit_s", arm.transit_s}, {"cpu_s", arm.trial.cpu_s}, {"wall_s", arm_wall},
                      {"max_tracking_error_rad", arm.trial.max_tracking_error_rad}};
        if (!pictures_dir.empty() && pictures < picture_count) {
          ++pictures;
          write_picture(pictures_dir + "/" + kind + "_seed" + std::to_string(seed) + "_grasp" + std::to_string(k) + ".png", world,
                        looks, hand, g, arm, floating);
        }
      }
      std::fprintf(stderr, "[%s seed %d grasp %d] floating %s (%.2f s cpu) | arm %s (%.2f s wall)\n", kind.c_str(), seed, k,
                   row["floating"]["outcome"].get<std::string>().c_str(), floating.cpu_s,
                   row["arm"]["outcome"].get<std::string>().c_str(), arm_wall);
      out << row.dump() << "\n" << std::flush;
      rows.push_back(std::move(row));
    }
  }

  // Summary over every row of this kind (resumed ones included).
  const std::vector<std::string> names = {"success", "drop", "fail", "invalid"};
  int confusion[3][4] = {};
  int executed = 0, agree = 0;
  double floating_cpu = 0, arm_trial_cpu = 0, arm_sim_s = 0, arm_wall = 0, max_tracking = 0;
  for (const json& r : rows) {
    const auto f = std::find(names.begin(), names.end(), r["floating"]["outcome"].get<std::string>()) - names.begin();
    const auto a = std::find(names.begin(), names.end(), r["arm"]["outcome"].get<std::string>()) - names.begin();
    ++confusion[f][a];
    floating_cpu += r["floating"]["cpu_s"].get<double>();
    if (a == 3) continue;
    ++executed;
    agree += f == a;
    arm_trial_cpu += r["arm"]["cpu_s"].get<double>();
    arm_sim_s += r["arm"]["simulated_s"].get<double>() + r["arm"]["transit_s"].get<double>();
    arm_wall += r["arm"]["wall_s"].get<double>();
    max_tracking = std::max(max_tracking, r["arm"]["max_tracking_error_rad"].get<double>());
  }
  std::printf("%s scenes, %zu grasps: the arm executed %d (the rest had no IK plan or no collision-free path)\n",
              kind.c_str(), rows.size(), executed);
  std::printf("| floating \\ arm | success | drop | fail | not executed |\n|---|---|---|---|---|\n");
  for (int f = 0; f < 3; ++f)
    std::printf("| %s | %d | %d | %d | %d |\n", names[f].c_str(), confusion[f][0], confusion[f][1], confusion[f][2], confusion[f][3]);
  if (executed > 0)
    std::printf("agreement on executed grasps: %d/%d = %.0f %%\n", agree, executed, 100.0 * agree / executed);
  if (!rows.empty())
    std::printf("floating trials: %.2f trials/s per core (%.2f s CPU each)\n", rows.size() / floating_cpu, floating_cpu / rows.size());
  if (executed > 0)
    std::printf("arm execution: %.2f s simulated (transit + grasp) in %.2f s wall each = %.2fx real time; grasp trial alone "
                "%.2f s CPU (%.2f trials/s); largest joint tracking error %.3f rad\n",
                arm_sim_s / executed, arm_wall / executed, arm_sim_s / arm_wall, arm_trial_cpu / executed,
                executed / arm_trial_cpu, max_tracking);
  return 0;
}
