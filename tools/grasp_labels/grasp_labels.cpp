// agdds_label_grasps: ground-truth labels for grasp learning. For a seeded scene (pile, packed or
// a single object) it samples antipodal grasp candidates around the target, runs the
// floating-gripper trial on each and writes one JSON line per candidate (pose, outcome class,
// finger widths, contact facts). The file starts with a header line naming the scene and the
// sampling; --resume continues a file whose header matches (same seed -> same candidates), so an
// interrupted run loses at most the trial in progress. Progress goes to stderr.

#include "agdds/cli/cli.hpp"
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <system_error>

#include "agdds/arm_sim/grasp_sampling.hpp"
#include "agdds/arm_sim/grasp_trial.hpp"
#include "agdds/arm_sim/scene_generation.hpp"
#include "agdds/arm_sim/scene_rendering.hpp"
#include "agdds/image_io/image_io.hpp"
#include "agdds/arm_sim/arm_world.hpp"

namespace agdds {
namespace {

using nlohmann::json;
using geometry::Pose;

json vec(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

json pose_json(const Pose& T) {
  const Eigen::Quaterniond q(T.linear());
  return {{"position", vec(T.translation())}, {"quaternion_wxyz", json::array({q.w(), q.x(), q.y(), q.z()})}};
}

json label_json(int index, const arm_sim::SampledGrasp& g, double opening_m, const arm_sim::GraspTrialResult& r,
               const std::string& arm_reason) {
  return {{"type", "label"},
          {"arm_executable", arm_reason.empty()},
          {"arm_reason", arm_reason},
          {"index", index},
          {"world_T_tcp", pose_json(g.world_T_tcp)},
          {"object_width_m", g.width_m},
          {"opening_m", opening_m},
          {"contact_a", vec(g.contact_a)},
          {"contact_b", vec(g.contact_b)},
          {"outcome", arm_sim::outcome_name(r.outcome)},
          {"detail", r.detail},
          {"closed_width_m", r.closed_width_m},
          {"final_width_m", r.final_width_m},
          {"target_lift_m", r.target_lift_m},
          {"target_max_displacement_m", r.target_max_displacement_m},
          {"lifted_other_id", r.lifted_other_id},
          {"fingers_on_target", r.fingers_on_target},
          {"touched_other_ids", r.touched_other_ids},
          {"free_objects", r.free_objects},
          {"support_objects", r.support_objects},
          {"simulated_s", r.simulated_s},
          {"cpu_s", r.cpu_s}};
}

// Reads an existing label file: its header and the indices already labelled. A last line without
// its newline (the run was killed while writing) is cut off so that appending stays valid.
json read_existing(const std::string& path, std::set<int>* done) {
  std::string text;
  {
    std::ifstream in(path, std::ios::binary);
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  const size_t last_newline = text.rfind('\n');
  const size_t keep = last_newline == std::string::npos ? 0 : last_newline + 1;
  if (keep != text.size()) {
    std::filesystem::resize_file(path, keep);
    text.resize(keep);
  }
  json header;
  size_t pos = 0;
  int line_no = 0;
  while (pos < text.size()) {
    const size_t end = text.find('\n', pos);
    const std::string line = text.substr(pos, end - pos);
    pos = end + 1;
    ++line_no;
    json j;
    try {
      j = json::parse(line);
    } catch (const json::exception& e) {
      throw std::runtime_error(path + ":" + std::to_string(line_no) + ": not JSON (" + e.what() + ")");
    }
    if (line_no == 1) {
      if (j.value("type", "") != "header") throw std::runtime_error(path + ": first line is not a label header");
      header = j;
    } else if (j.value("type", "") == "label") {
      done->insert(j.at("index").get<int>());
    }
  }
  return header;
}

void write_grasp_picture(const std::string& path, const arm_sim::Scene& scene, const arm_sim::HandAppearance& hand,
                         const Pose& tcp_T_hand, const arm_sim::SampledGrasp& g, double finger_open_m,
                         const arm_sim::GraspTrialResult& r, double pregrasp_m) {
  const auto cam = camera::PinholeCamera::from_horizontal_fov(400, 300, 60.0 * M_PI / 180.0);
  const Eigen::Vector3d centre = 0.5 * (g.contact_a + g.contact_b);
  // Looking along the hand's y axis (both fingers in view below the palm), from 15 deg above.
  const Eigen::Vector3d look = centre + Eigen::Vector3d(0, 0, 0.03);
  Eigen::Vector3d side = g.world_T_tcp.linear().col(1);
  side.z() = 0;
  side = side.norm() > 1e-3 ? side.normalized() : Eigen::Vector3d(-1, 0, 0);
  if (side.x() > 0) side = -side;  // from the robot's side of the table
  const Pose view = geometry::look_at(look + 0.38 * (std::cos(0.26) * side + std::sin(0.26) * Eigen::Vector3d::UnitZ()), look);
  auto render = [&](const arm_sim::Scene& s, const Pose& world_T_hand, double finger_q0, double finger_q1) {
    arm_sim::SceneRenderOptions o;
    o.extra_items = hand.items(world_T_hand, {finger_q0, finger_q1});
    o.robot_opacity = 0.45f;  // the fingers and the target show through the palm
    const arm_sim::RgbdFrame f = arm_sim::render_scene(s, cam, view, o);
    return image_io::RgbImage{f.width, f.height, f.rgb};
  };
  Pose pre = g.world_T_tcp;
  pre.translation() -= pregrasp_m * g.world_T_tcp.linear().col(2);
  const arm_sim::Scene after = arm_sim::scene_after_trial(scene, r);
  image_io::write_png(path, image_io::hstack({render(scene, pre * tcp_T_hand, finger_open_m, finger_open_m),
                                              render(scene, g.world_T_tcp * tcp_T_hand, finger_open_m, finger_open_m),
                                              render(after, r.final_world_T_hand, r.final_finger_q_m[0], r.final_finger_q_m[1])},
                                             {"pregrasp", "grasp (open)", std::string("after: ") + arm_sim::outcome_name(r.outcome)}));
}

int run(int argc, char** argv) {
  agdds::cli::App app{"Grasp labels of a seeded arm_sim scene by floating-gripper trials (JSON Lines)"};
  std::string kind = "pile", out, pictures_dir;
  std::uint64_t seed = 1, grasp_seed = 0;
  int objects = 10, target = -1, candidates = 64, pictures = 8, limit = -1;
  bool resume = false;
  std::string clutter = "target-only";
  double opening_margin = 0.02, accuracy = arm_sim::GraspTrialOptions{}.accuracy;
  app.add_option("--kind", kind, "scene kind")->check(agdds::cli::IsMember({"pile", "packed", "single"}));
  app.add_option("--seed", seed, "scene seed");
  app.add_option("--objects", objects, "objects in pile/packed scenes")->check(agdds::cli::Range(1, 30));
  app.add_option("--target", target, "object id to grasp (-1: the scene's target)");
  app.add_option("--candidates", candidates, "candidates to sample")->check(agdds::cli::Range(1, 100000));
  app.add_option("--grasp-seed", grasp_seed, "candidate sampling seed");
  app.add_option("--out", out, "label file (.jsonl)")->required();
  app.add_flag("--resume", resume, "continue an existing file with the same header");
  app.add_option("--limit", limit, "label at most this many candidates in this run (-1: all)");
  app.add_option("--clutter", clutter,
                 "other objects in the trial: target-only (fixed obstacles, fast), hand-path (objects in the hand's path "
                 "free, slow), all-free (reference, minutes per trial)")
      ->check(agdds::cli::IsMember({"target-only", "hand-path", "all-free"}));
  app.add_option("--opening-margin", opening_margin,
                 "fingers open to the candidate's width + this (m) before the approach, as arm_sim does; < 0: full stroke");
  app.add_option("--accuracy", accuracy, "integrator relative accuracy of the trials (speed against fidelity)")
      ->check(agdds::cli::Range(1e-4, 0.5));
  agdds::cli::Option* pictures_option =
      app.add_option("--pictures", pictures_dir, "folder (created if missing) for PNGs of grasps before and after execution");
  app.add_option("--picture-count", pictures, "with --pictures: PNGs of the first N candidates labelled in this run")
      ->needs(pictures_option)
      ->check(agdds::cli::PositiveNumber)
      ->capture_default_str();
  AGDDS_CLI_PARSE(app, argc, argv);

  // Everything that can refuse the run without the scene is checked before its settling (~10 s).
  const bool exists = std::filesystem::exists(out) && std::filesystem::file_size(out) > 0;
  if (exists && !resume) throw std::runtime_error(out + " exists: pass --resume to continue it, or choose another --out");
  for (const std::filesystem::path& dir : {std::filesystem::path(out).parent_path(), std::filesystem::path(pictures_dir)}) {
    std::error_code ec;
    if (!dir.empty()) std::filesystem::create_directories(dir, ec);
    if (ec) throw std::runtime_error("cannot create the folder " + dir.string() + ": " + ec.message());
  }

  const robot::RobotDescription robot = robot::parse_urdf_file(std::string(AGDDS_ARM_SIM_MODELS_DIR) + "/panda_like.urdf");
  arm_sim::SceneOptions so;
  so.object_count = kind == "single" ? 1 : objects;
  so.cache_dir = arm_sim::default_scene_cache_dir();
  arm_sim::SettleReport rep;
  arm_sim::Scene scene = kind == "pile" ? arm_sim::generate_pile_scene(seed, so, &rep) : arm_sim::generate_packed_scene(seed, so, &rep);
  if (!rep.cache_problem.empty()) std::fprintf(stderr, "settled-scene cache: %s\n", rep.cache_problem.c_str());
  if (kind == "single") scene.kind = "single";
  if (scene.objects.empty()) throw std::runtime_error("the generated scene is empty");
  if (target >= 0) {
    (void)scene.object(target);  // std::out_of_range with the id below
    scene.target_id = target;
  }
  std::fprintf(stderr, "scene %s seed %llu: %zu objects, target %d (%s), settled in %.2f s CPU\n", scene.kind.c_str(),
               (unsigned long long)seed, scene.objects.size(), scene.target_id,
               arm_sim::family_name(scene.object(scene.target_id).model.family), rep.cpu_s);

  arm_sim::GraspSamplingOptions sampling;
  sampling.count = candidates;
  sampling.seed = grasp_seed;
  const std::vector<arm_sim::SampledGrasp> grasps = arm_sim::sample_antipodal_grasps(scene, scene.target_id, sampling);
  arm_sim::GraspTrialOptions trial;
  using Clutter = arm_sim::GraspTrialOptions::Clutter;
  trial.accuracy = accuracy;
  trial.clutter = clutter == "all-free" ? Clutter::kAllFree : clutter == "hand-path" ? Clutter::kHandPath : Clutter::kTargetOnly;

  json header = {{"type", "header"},
                 {"tool", "agdds_label_grasps"},
                 {"format", 2},
                 {"scene", {{"kind", scene.kind}, {"seed", seed}, {"objects_requested", so.object_count},
                            {"objects", scene.objects.size()}, {"target_id", scene.target_id},
                            {"target_family", arm_sim::family_name(scene.object(scene.target_id).model.family)},
                            {"pose_hash", std::to_string(scene.pose_hash())}}},
                 {"sampling", {{"method", "antipodal"}, {"seed", grasp_seed}, {"requested", candidates},
                               {"sampled", grasps.size()}}},
                 {"trial", {{"pregrasp_m", trial.pregrasp_m}, {"lift_m", trial.lift_m},
                            {"finger_force_n", trial.finger_force_n}, {"clutter", clutter},
                            {"opening_margin_m", opening_margin}, {"accuracy", accuracy}}}};
  std::set<int> done;
  if (exists) {
    const json old = read_existing(out, &done);
    if (old != header)
      throw std::runtime_error(out + " was written for another scene, sampling or trial setting; header there: " + old.dump() +
                               ", here: " + header.dump());
    std::fprintf(stderr, "resuming %s: %zu of %zu candidates labelled\n", out.c_str(), done.size(), grasps.size());
  }
  std::ofstream file(out, std::ios::app);
  if (!file) throw std::runtime_error("cannot open " + out + " for writing");
  if (!exists) file << header.dump() << '\n' << std::flush;

  const int hand = robot.link_index(trial.hand_link);
  Pose hand_T_tcp = Pose::Identity();
  for (int l = robot.link_index(trial.tcp_link); l != hand; l = robot.joints[robot.links[l].parent_joint].parent_link)
    hand_T_tcp = robot.joints[robot.links[l].parent_joint].parent_T_joint * hand_T_tcp;
  const arm_sim::HandAppearance hand_looks(robot, trial.hand_link);

  arm_sim::WorldConfig world_config;
  world_config.urdf_path = std::string(AGDDS_ARM_SIM_MODELS_DIR) + "/panda_like.urdf";
  arm_sim::ArmWorld world(world_config);
  world.set_scene(scene);
  int counts[3] = {0, 0, 0}, ran = 0, arm_executable = 0;
  double cpu = 0;
  for (size_t i = 0; i < grasps.size(); ++i) {
    if (done.count(static_cast<int>(i))) continue;
    if (limit >= 0 && ran >= limit) break;
    const arm_sim::GraspCandidate candidate{grasps[i].world_T_tcp, opening_margin < 0 ? 2 * arm_sim::kFingerStrokeM
                                                                                      : arm_sim::preshape_opening(grasps[i].width_m, opening_margin)};
    const arm_sim::GraspTrialResult r = arm_sim::run_floating_grasp_trial(scene, robot, candidate, trial);
    // Can the arm execute it as arm_sim would (IK plan, free path to the pregrasp, arm clear of the
    // scene)? The floating trial starts at the pregrasp and does not ask.
    const auto arm_plan = world.plan_grasp(candidate, trial.lift_m);
    const std::string arm_reason = arm_plan ? std::string() : arm_plan.failure().reason;
    if (arm_plan) ++arm_executable;
    file << label_json(static_cast<int>(i), grasps[i], candidate.opening_m, r, arm_reason).dump() << '\n' << std::flush;
    ++counts[static_cast<int>(r.outcome)];
    ++ran;
    cpu += r.cpu_s;
    std::fprintf(stderr, "label %zu/%zu: %-7s fingers on target %d, closed %.4f m, final %.4f m, %d free + %d fixed objects, "
                 "%.2f s CPU (%.2f trials/s so far)\n", i + 1, grasps.size(), arm_sim::outcome_name(r.outcome),
                 r.fingers_on_target, r.closed_width_m, r.final_width_m, r.free_objects, r.support_objects, r.cpu_s, ran / cpu);
    if (!pictures_dir.empty() && ran <= pictures) {
      const std::string png = pictures_dir + "/grasp_" + std::to_string(i) + "_" + arm_sim::outcome_name(r.outcome) + ".png";
      write_grasp_picture(png, scene, hand_looks, hand_T_tcp.inverse(Eigen::Isometry), grasps[i], candidate.finger_q_m(), r,
                          trial.pregrasp_m);
    }
  }
  std::printf("labelled %d candidates in this run (%zu sampled, %zu before): success %d, drop %d, fail %d; executable by "
              "the arm %d; %.2f s CPU, %.2f trials/s\n", ran, grasps.size(), done.size(), counts[0], counts[1], counts[2],
              arm_executable, cpu, ran > 0 ? ran / cpu : 0.0);
  return 0;
}

}  // namespace
}  // namespace agdds

int main(int argc, char** argv) {
  try {
    return agdds::run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "agdds_label_grasps: %s\n", e.what());
    return 1;
  }
}
