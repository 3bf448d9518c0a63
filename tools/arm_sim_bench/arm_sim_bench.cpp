// arm_sim_bench: render time of a 320x240 RGB-D frame of a 10-object pile (goal <= 20 ms on one
// core), with and without the robot in view, the CPU time of settling the pile, camera-view IK and
// the floating-gripper trial rate on sampled grasps (target alone and inside the pile), and the
// path check and simulated arm move of camera moves. --piles N settles N piles (seeds seed ..
// seed + N - 1, never from the settled-scene cache) and runs the pile trials in each, for medians.

#include "agdds/cli/cli.hpp"
#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <cstdio>
#include <string>
#include <vector>

#include "agdds/arm_sim/arm_motion.hpp"
#include "agdds/arm_sim/grasp_sampling.hpp"
#include "agdds/arm_sim/grasp_trial.hpp"
#include "agdds/arm_sim/scene_generation.hpp"
#include "agdds/arm_sim/scene_rendering.hpp"
#include "agdds/robot/collision_check.hpp"
#include "agdds/robot/inverse_kinematics.hpp"

using namespace agdds;

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  agdds::cli::App app{"arm_sim renderer and scene benchmark"};
  int width = 320, height = 240, frames = 200, objects = 10, trials = 10, piles = 1;
  std::uint64_t seed = 1;
  bool against_reference = false;
  arm_sim::GraspTrialOptions trial;  // the measured trials' settings: the defaults unless overridden
  bool no_early_stops = false;
  app.add_option("--width", width);
  app.add_option("--height", height);
  app.add_option("--frames", frames, "frames per configuration")->check(agdds::cli::PositiveNumber);
  app.add_option("--objects", objects)->check(agdds::cli::PositiveNumber);
  app.add_option("--seed", seed);
  app.add_option("--trials", trials, "sampled grasp candidates per trial benchmark (per pile)")->check(agdds::cli::PositiveNumber);
  app.add_option("--piles", piles, "piles to settle and run the pile trials in (seeds --seed onwards)")->check(agdds::cli::PositiveNumber);
  app.add_flag("--against-reference", against_reference,
               "run every pile trial again with the reference settings (accuracy 1e-2, transition velocity 1e-3, "
               "default hand meshes, no early stops) and report how often the outcomes agree");
  app.add_option("--trial-accuracy", trial.accuracy, "the measured trials' CPodes accuracy")->capture_default_str();
  app.add_option("--trial-transition-velocity", trial.transition_velocity_mps, "the measured trials' friction transition velocity (m/s)")
      ->capture_default_str();
  app.add_option("--trial-hand-divisions", trial.hand_box_divisions, "the measured trials' quads per hand box edge (0 = default meshes)")
      ->capture_default_str();
  app.add_flag("--trial-no-early-stops", no_early_stops, "the measured trials run to the end of the schedule");
  AGDDS_CLI_PARSE(app, argc, argv);
  trial.stop_when_decided = !no_early_stops;

  arm_sim::SceneOptions so;
  so.object_count = objects;
  std::vector<arm_sim::Scene> pile_scenes;
  std::vector<double> settle_cpu;
  for (int k = 0; k < piles; ++k) {
    arm_sim::SettleReport rep;
    pile_scenes.push_back(arm_sim::generate_pile_scene(seed + k, so, &rep));
    settle_cpu.push_back(rep.cpu_s);
    std::printf("pile seed %llu: %zu objects, settled %.2f s simulated in %.2f s CPU\n", (unsigned long long)(seed + k),
                pile_scenes.back().objects.size(), rep.simulated_s, rep.cpu_s);
  }
  if (piles > 1)
    std::printf("pile settling over %d piles: median %.2f s CPU, min %.2f, max %.2f\n", piles, median(settle_cpu),
                *std::min_element(settle_cpu.begin(), settle_cpu.end()), *std::max_element(settle_cpu.begin(), settle_cpu.end()));
  const arm_sim::Scene& scene = pile_scenes.front();
  size_t tris = 0;
  for (const auto& o : scene.objects) tris += o.model.render_mesh.triangles.size();
  std::printf("object triangles: %zu\n", tris);

  const auto cam = camera::PinholeCamera::from_horizontal_fov(width, height, M_PI / 2);
  const auto model = robot::RobotModel::from_urdf_file(std::string(AGDDS_ARM_SIM_MODELS_DIR) + "/panda_like.urdf");
  const arm_sim::RobotAppearance looks(model);
  const geometry::Pose view = geometry::look_at(scene.workspace_centre_m + Eigen::Vector3d(-0.25, 0.1, 0.35), scene.workspace_centre_m);
  arm_sim::SceneRenderOptions with_robot;
  with_robot.robot = &looks;
  with_robot.robot_q = model.neutral_q();

  // Interleaved A/B runs: the machine's speed can drift by about 1.4x mid-run.
  std::vector<double> plain_ms, robot_ms;
  double valid = 0.0;
  for (int i = 0; i < frames; ++i) {
    auto t0 = std::chrono::steady_clock::now();
    const auto f = arm_sim::render_scene(scene, cam, view);
    auto t1 = std::chrono::steady_clock::now();
    const auto g = arm_sim::render_scene(scene, cam, view, with_robot);
    auto t2 = std::chrono::steady_clock::now();
    plain_ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    robot_ms.push_back(std::chrono::duration<double, std::milli>(t2 - t1).count());
    valid = f.valid_depth_ratio() + 0.0 * g.width;
  }
  std::printf("render %dx%d scene+table: median %.2f ms, min %.2f ms (valid depth %.2f)\n", width, height,
              median(plain_ms), *std::min_element(plain_ms.begin(), plain_ms.end()), valid);
  std::printf("render %dx%d scene+table+robot: median %.2f ms, min %.2f ms\n", width, height, median(robot_ms),
              *std::min_element(robot_ms.begin(), robot_ms.end()));

  // Reachability of candidate wrist views as view selection draws them (method.md section 6):
  // radius U[0.3, 0.5], polar U[0, pi/3], azimuth U[pi/8, 15 pi/8] about the workspace centre.
  std::mt19937 rng(static_cast<std::mt19937::result_type>(seed));
  std::uniform_real_distribution<double> U(0.0, 1.0);
  std::vector<double> ik_ms, check_ms, move_ms;
  double moved_s = 0.0;
  int reachable = 0;
  const int views = 100;
  std::vector<robot::Obstacle> obstacles;
  for (const auto& o : scene.objects) obstacles.push_back(robot::Obstacle::from_mesh(o.id, o.model.render_mesh, o.world_T_object));
  const robot::CollisionChecker checker(model, obstacles);
  const Eigen::VectorXd ready = arm_sim::ready_configuration(model);
  for (int i = 0; i < views; ++i) {
    const double r = 0.3 + 0.2 * U(rng), th = M_PI / 3 * U(rng), ph = M_PI / 8 + 14 * M_PI / 8 * U(rng);
    const Eigen::Vector3d eye = scene.workspace_centre_m + r * Eigen::Vector3d(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th));
    const auto t0 = std::chrono::steady_clock::now();
    const robot::IkResult ik = robot::solve_ik(model, "camera_link", geometry::look_at(eye, scene.workspace_centre_m));
    ik_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    reachable += ik.reachable;
    if (!ik.reachable) continue;
    // The camera move as arm_sim runs it: check the direct joint path, then simulate it.
    const auto t1 = std::chrono::steady_clock::now();
    const bool free = !checker.check_path({ready, ik.q}).collides;
    const auto t2 = std::chrono::steady_clock::now();
    check_ms.push_back(std::chrono::duration<double, std::milli>(t2 - t1).count());
    if (!free || move_ms.size() >= 20) continue;
    const arm_sim::ArmMotionResult m = arm_sim::simulate_arm_motion(model, arm_sim::timed_joint_path(model, {ready, ik.q}));
    move_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t2).count());
    moved_s += m.simulated_s;
  }
  std::printf("camera-view IK (17 seeds max): median %.2f ms, max %.2f ms, reachable %d/%d\n", median(ik_ms),
              *std::max_element(ik_ms.begin(), ik_ms.end()), reachable, views);
  if (!check_ms.empty() && !move_ms.empty()) {
    double move_total = 0;
    for (double m : move_ms) move_total += m;
    std::printf("path check ready -> view (0.02 rad steps, 10 objects): median %.2f ms, max %.2f ms; simulated moves: %zu, "
                "median %.1f ms CPU, %.1f s simulated in %.2f s = %.1fx real time\n",
                median(check_ms), *std::max_element(check_ms.begin(), check_ms.end()), move_ms.size(), median(move_ms),
                moved_s, move_total / 1000, moved_s / (move_total / 1000));
  }

  // Floating-gripper trials on sampled antipodal candidates (what agdds_label_grasps runs): the
  // pile's target alone on the table, then inside the pile (target free, touching neighbours
  // fixed: GraspTrialOptions::Clutter::kTargetOnly).
  // Returns each trial's CPU seconds.
  // The settings the speed work started from (docs/arm_sim.md): the defaults must give the same
  // outcomes on nearly every pile grasp.
  arm_sim::GraspTrialOptions reference;
  reference.accuracy = 1e-2;
  reference.transition_velocity_mps = 1e-3;
  reference.hand_box_divisions = 0;
  reference.stop_when_decided = false;
  std::vector<double> reference_cpu;
  int agreed = 0;
  auto time_trials = [&](const arm_sim::Scene& s, std::uint64_t sampling_seed, const char* what, bool compare) {
    arm_sim::GraspSamplingOptions so;
    so.count = trials;
    so.seed = sampling_seed;
    const auto grasps = arm_sim::sample_antipodal_grasps(s, s.target_id, so);
    int counts[3] = {0, 0, 0};
    double cpu = 0.0, simulated = 0.0;
    int max_steps = 0;
    std::vector<double> each;
    for (const auto& g : grasps) {
      const arm_sim::GraspTrialResult r = arm_sim::run_floating_grasp_trial(s, model.description(), {g.world_T_tcp}, trial);
      ++counts[static_cast<int>(r.outcome)];
      cpu += r.cpu_s;
      simulated += r.simulated_s;
      max_steps = std::max(max_steps, r.integrator_steps);
      each.push_back(r.cpu_s);
      if (compare) {
        const arm_sim::GraspTrialResult ref = arm_sim::run_floating_grasp_trial(s, model.description(), {g.world_T_tcp}, reference);
        reference_cpu.push_back(ref.cpu_s);
        agreed += ref.outcome == r.outcome;
        if (ref.outcome != r.outcome)
          std::printf("  %s: outcome %s, reference %s (%.2f s against %.2f s CPU)\n", what, arm_sim::outcome_name(r.outcome),
                      arm_sim::outcome_name(ref.outcome), r.cpu_s, ref.cpu_s);
      }
    }
    std::printf("floating-gripper trials, %s (%s target): %zu in %.2f s CPU = %.2f trials/s, %.2fx real time "
                "(success %d, drop %d, fail %d; at most %d integrator steps)\n", what,
                arm_sim::family_name(s.object(s.target_id).model.family), grasps.size(), cpu, grasps.size() / cpu,
                simulated / cpu, counts[0], counts[1], counts[2], max_steps);
    return each;
  };
  arm_sim::Scene single = scene;
  single.objects = {scene.object(scene.target_id)};
  time_trials(single, seed, "target alone", false);
  std::vector<double> pile_trial_cpu;
  for (int k = 0; k < piles; ++k) {
    const std::string what = piles > 1 ? "in pile " + std::to_string(seed + k) : std::string("in the pile");
    for (double c : time_trials(pile_scenes[k], seed + k, what.c_str(), against_reference)) pile_trial_cpu.push_back(c);
  }
  if (piles > 1 && !pile_trial_cpu.empty())
    std::printf("pile trials over %d piles: %zu trials, median %.3f s CPU per trial = %.2f trials/s per core\n", piles,
                pile_trial_cpu.size(), median(pile_trial_cpu), 1.0 / median(pile_trial_cpu));
  if (const int compared = static_cast<int>(reference_cpu.size()); compared > 0)
    std::printf("reference settings on the same %d pile trials: median %.3f s CPU per trial = %.2f trials/s per core; "
                "outcomes equal on %d of %d (%.1f %%)\n", compared, median(reference_cpu), 1.0 / median(reference_cpu), agreed,
                compared, 100.0 * agreed / compared);
  return 0;
}
