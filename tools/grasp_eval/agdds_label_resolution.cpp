// agdds_label_resolution: how far a grasp label holds when the grasp moves a little
// (docs/grasp_model.md, "How sharp the labels are").
//
// A model that sees the scene through a map whose target surface sits 4-5 mm from the true one
// (docs/mapping.md, Target fidelity) cannot tell apart grasps a millimetre or two apart. So the
// best ranking any such model can reach is that of the local success rate: for each labelled grasp
// of the held-out scenes, K copies perturbed on SE(3) (--translation-mm, --rotation-deg per axis)
// are labelled exactly as the dataset labels (the hand pre-check, then the floating trial, with
// the label's own opening), in the scene regenerated from its seed. It reports
//  - the replay: the unperturbed label run again (must agree: the same scene, the same trial);
//  - how often a perturbed copy's outcome differs from its label, by the label's source;
//  - the AP of the local success rate (the mean over the K copies, the label itself left out)
//    against the labels: the AP a model could reach at that resolution if it knew the true scene.
// JSON + Markdown in --out-dir; deterministic for a seed with any --threads.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "agdds/arm_sim/grasp_precheck.hpp"
#include "agdds/arm_sim/grasp_trial.hpp"
#include "agdds/cli/cli.hpp"
#include "agdds/grasp/se3_noise.hpp"
#include "agdds/grasp_eval/grasp_eval_metrics.hpp"
#include "agdds/robot/robot_description.hpp"
#include "agdds/splat/thread_pool.hpp"
#include "grasp_dataset_io.hpp"
#include "grasp_dataset_scene.hpp"

namespace agdds {
namespace {

using nlohmann::json;
using geometry::Pose;
using Clock = std::chrono::steady_clock;

constexpr double kPi = 3.14159265358979323846;

struct Options {
  std::vector<std::string> shards = {"data/grasp_dataset"};
  std::string split = "test";
  int max_scenes = 0;
  std::uint64_t first_seed = 0, end_seed = ~0ull;  ///< --seeds FIRST:END
  int max_labels_per_scene = 0;  ///< 0 = all
  int copies = 4;
  double translation_mm = 2.0, rotation_deg = 2.0;
  int threads = 2;
  std::uint64_t seed = 1;
  std::string out_dir = "out/label_resolution";
};

/// One label and what its copies gave.
struct LabelRun {
  std::string source, by;
  bool success = false;
  bool replay_success = false;
  std::vector<bool> copy_success;
};

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), f, v);
  return buf;
}

int run(int argc, char** argv) {
  cli::App app{"How far grasp labels hold under small SE(3) perturbations: replay agreement, flip rates, and the AP of the local success rate"};
  Options o;
  app.add_option("--shards", o.shards, "shard files or folders of shard_*.zst (read only)");
  app.add_option("--split", o.split, "records of this split are used")->capture_default_str();
  std::string seeds;
  app.add_option("--seeds", seeds, "only scenes with FIRST <= seed < END (FIRST:END), e.g. to split a run over machines");
  app.add_option("--max-scenes", o.max_scenes, "at most this many scenes, in seed order (0 = all)")->check(cli::Range(0, 1000000));
  app.add_option("--max-labels-per-scene", o.max_labels_per_scene, "every (n / this)-th label of a scene (0 = all)")
      ->check(cli::Range(0, 100000));
  app.add_option("--copies", o.copies, "perturbed copies per label")->check(cli::Range(1, 1000))->capture_default_str();
  app.add_option("--translation-mm", o.translation_mm, "standard deviation of the tcp shift per axis (mm)")
      ->check(cli::Range(0.0, 100.0))->capture_default_str();
  app.add_option("--rotation-deg", o.rotation_deg, "standard deviation of the rotation per axis (degrees)")
      ->check(cli::Range(0.0, 90.0))->capture_default_str();
  app.add_option("--threads", o.threads, "threads (results do not depend on it)")->check(cli::Range(1, 64))->capture_default_str();
  app.add_option("--seed", o.seed, "perturbation seed")->capture_default_str();
  app.add_option("--out-dir", o.out_dir, "resolution.json and resolution.md go here")->capture_default_str();
  AGDDS_CLI_PARSE(app, argc, argv);
  if (!seeds.empty() && (std::sscanf(seeds.c_str(), "%lu:%lu", &o.first_seed, &o.end_seed) != 2 || o.end_seed <= o.first_seed))
    throw std::runtime_error("--seeds must be FIRST:END with END > FIRST");

  const auto t0 = Clock::now();
  const robot::RobotDescription robot = robot::parse_urdf_file(std::string(AGDDS_ARM_SIM_MODELS_DIR) + "/panda_like.urdf");
  const arm_sim::GraspTrialOptions trial;  // the dataset's trial settings
  splat::ThreadPool pool(o.threads);

  std::vector<json> records;
  for (const std::string& file : grasp_dataset::shard_files(o.shards))
    for (json& rec : grasp_dataset::read_shard(file)) {
      if (o.max_scenes && static_cast<int>(records.size()) >= o.max_scenes) break;
      if (rec.value("type", "") != "scene" || rec.value("split", "") != o.split || !rec.contains("grasps")) continue;
      const std::uint64_t seed = rec.at("seed").get<std::uint64_t>();
      if (seed >= o.first_seed && seed < o.end_seed) records.push_back(std::move(rec));
    }
  if (records.empty()) throw std::runtime_error("no " + o.split + " scene in the shards");
  std::fprintf(stderr, "%zu %s scenes; %d perturbed copies per label at %.1f mm / %.1f deg per axis\n", records.size(),
               o.split.c_str(), o.copies, o.translation_mm, o.rotation_deg);

  // Figures of the runs that `keep` takes: counts, replay agreement, flips, the local rate's AP.
  auto figures = [](const std::vector<LabelRun>& of, auto&& keep) {
    std::vector<double> local;
    std::vector<bool> label;
    int n = 0, replay = 0, copies = 0, flips = 0, successes = 0;
    for (const LabelRun& r : of) {
      if (!keep(r)) continue;
      ++n;
      successes += r.success;
      replay += r.replay_success == r.success;
      int ok = 0;
      for (bool c : r.copy_success) ok += c, flips += c != r.success, ++copies;
      local.push_back(static_cast<double>(ok) / r.copy_success.size());
      label.push_back(r.success);
    }
    json j = {{"labels", n}, {"successes", successes}, {"replay_agree", replay}, {"copies", copies}, {"flips", flips},
              {"flip_rate", copies ? static_cast<double>(flips) / copies : 0.0}};
    const double ap = n ? grasp_eval::average_precision(local, label) : NAN;
    j["local_rate_ap"] = std::isfinite(ap) ? json(ap) : json(nullptr);
    return j;
  };
  const auto every = [](const LabelRun&) { return true; };

  std::vector<LabelRun> runs;
  json scenes = json::array(), replay_mismatches = json::array();
  int scenes_skipped = 0;
  for (std::size_t k = 0; k < records.size(); ++k) {
    const json& rec = records[k];
    const std::uint64_t seed = rec.at("seed").get<std::uint64_t>();
    const auto ts = Clock::now();
    arm_sim::Scene scene = grasp_dataset::generate_dataset_scene(seed);
    if (std::to_string(scene.pose_hash()) != rec.value("pose_hash", std::string())) {
      std::fprintf(stderr, "seed %llu: the regenerated scene differs from the record (pose hash): skipped\n", (unsigned long long)seed);
      ++scenes_skipped;
      continue;
    }
    const arm_sim::HandClearanceCheck precheck(scene, robot, trial);
    const json& grasps = rec.at("grasps");
    std::vector<int> chosen;
    const int n = static_cast<int>(grasps.size());
    const int take = o.max_labels_per_scene > 0 ? std::min(n, o.max_labels_per_scene) : n;
    for (int j = 0; j < take; ++j) chosen.push_back(static_cast<int>(static_cast<long>(j) * n / take));
    std::vector<LabelRun> scene_runs(chosen.size());
    // One task per (label, copy); copy 0 is the replay. Each copy draws from its own stream.
    const int per = o.copies + 1;
    std::vector<char> outcome(chosen.size() * per, 0);
    pool.parallel_for(static_cast<int>(outcome.size()), [&](int task, int) {
      const json& g = grasps[chosen[task / per]];
      const int copy = task % per;
      Pose p = grasp_dataset::pose_from_json(g.at("world_T_tcp"));
      if (copy > 0) {
        std::mt19937_64 rng(grasp::sample_stream_seed(o.seed, (seed * 100003u + chosen[task / per]) * 1009u + copy));
        p = grasp::perturb_grasp(p, o.rotation_deg * kPi / 180.0, o.translation_mm * 1e-3, rng);
      }
      // Labels without an opening (the model's own samples) were tried with the hand fully open.
      outcome[task] = arm_sim::label_grasp(scene, robot, precheck, trial, {p, g.value("opening_m", 2 * arm_sim::kFingerStrokeM)})
                          .outcome == arm_sim::GraspOutcome::kSuccess;
    });
    for (std::size_t i = 0; i < chosen.size(); ++i) {
      const json& g = grasps[chosen[i]];
      LabelRun& r = scene_runs[i];
      r.source = g.value("source", "?");
      r.by = g.value("by", "?");
      r.success = g.at("outcome").get<std::string>() == "success";
      r.replay_success = outcome[i * per] != 0;
      if (r.replay_success != r.success)
        replay_mismatches.push_back({{"seed", seed}, {"label", chosen[i]}, {"source", r.source}, {"by", r.by},
                                     {"outcome", g.at("outcome")}, {"replay_success", r.replay_success}});
      for (int c = 1; c < per; ++c) r.copy_success.push_back(outcome[i * per + c] != 0);
    }
    const json f = figures(scene_runs, every);
    const int replay_ok = f["replay_agree"], flips = f["flips"], copies = f["copies"];
    const double s = std::chrono::duration<double>(Clock::now() - ts).count();
    const double elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
    std::fprintf(stderr, "seed %llu (%zu of %zu): %zu labels, replay %d/%zu, %d of %d copies flip; %.0f s, ETA %.0f s\n",
                 (unsigned long long)seed, k + 1, records.size(), chosen.size(), replay_ok, chosen.size(), flips, copies, s,
                 elapsed / (k + 1) * (records.size() - k - 1));
    scenes.push_back({{"seed", seed}, {"labels", chosen.size()}, {"replay_agree", replay_ok}, {"copies", copies}, {"flips", flips},
                      {"seconds", s}});
    runs.insert(runs.end(), scene_runs.begin(), scene_runs.end());
  }

  // Figures overall and by (source, by).
  json result = {{"split", o.split}, {"scenes", scenes}, {"scenes_skipped", scenes_skipped},
                 {"replay_mismatches", replay_mismatches}, {"copies", o.copies},
                 {"translation_mm", o.translation_mm}, {"rotation_deg", o.rotation_deg}, {"seed", o.seed},
                 {"all", figures(runs, every)},
                 {"physics", figures(runs, [](const LabelRun& r) { return r.by == "physics"; })}};
  std::map<std::string, int> sources;
  for (const LabelRun& r : runs) ++sources[r.source];
  for (const auto& [source, count] : sources) {
    (void)count;
    result["by_source"][source] = figures(runs, [&](const LabelRun& r) { return r.source == source; });
  }
  const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  result["seconds"] = seconds;

  std::string md = "Label resolution: " + std::to_string(runs.size()) + " labels of " + std::to_string(scenes.size()) + " " +
                   o.split + " scenes, " + std::to_string(o.copies) + " copies each perturbed by " +
                   fmt("%.1f", o.translation_mm) + " mm / " + fmt("%.1f", o.rotation_deg) + " deg per axis (seed " +
                   std::to_string(o.seed) + ", " + fmt("%.0f", seconds) + " s)\n\n";
  md += "| labels | count | successes | replay agrees | copies whose outcome differs | AP of the local success rate |\n";
  md += "|---|---|---|---|---|---|\n";
  auto row = [&](const std::string& name, const json& j) {
    md += "| " + name + " | " + std::to_string(j["labels"].get<int>()) + " | " + std::to_string(j["successes"].get<int>()) + " | " +
          std::to_string(j["replay_agree"].get<int>()) + " | " + std::to_string(j["flips"].get<int>()) + " of " +
          std::to_string(j["copies"].get<int>()) + " (" + fmt("%.1f", 100.0 * j["flip_rate"].get<double>()) + " %) | " +
          (j["local_rate_ap"].is_null() ? std::string("-") : fmt("%.3f", j["local_rate_ap"].get<double>())) + " |\n";
  };
  row("all", result["all"]);
  row("physics-labelled", result["physics"]);
  for (const auto& [source, j] : result["by_source"].items()) row("source " + source, j);
  std::filesystem::create_directories(o.out_dir);
  std::ofstream(o.out_dir + "/resolution.json") << result.dump(2) << "\n";
  std::ofstream(o.out_dir + "/resolution.md") << md;
  std::printf("%s\nwrote %s/resolution.json, resolution.md\n", md.c_str(), o.out_dir.c_str());
  return 0;
}

}  // namespace
}  // namespace agdds

int main(int argc, char** argv) {
  try {
    return agdds::run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "agdds_label_resolution: %s\n", e.what());
    return 1;
  }
}
