// agdds_eval_grasp_model: a grasp-model weights file evaluated on held-out scenes
// (docs/grasp_model.md, Evaluation; the columns of the seed paper's Table 5). Scenes: the "test"
// split records of the dataset shards, and optionally extra seeds never used in training,
// generated on the fly exactly as agdds_grasp_dataset does. Per scene and stored map (views 2..5):
//  - p_S of every labelled grasp -> AP (successes vs the rest) and ECE against the labels;
//  - grasps sampled by annealed Langevin on E_S -> Ang/Trans (acc.) and (rec.) against the scene's
//    successful labels;
//  - some sampled grasps, and the highest-p_S one, executed by the floating-gripper trial after the
//    dataset's HandClearanceCheck (a blocked hand is a failure) -> ECE of executed grasps, and the
//    best grasp's success rate per number of views.
// One row per weights file (its head is part of its architecture). Writes eval.json, eval.md and
// reliability.png to --out-dir. Seeded and deterministic; progress with ETA on stderr.

#include "agdds/cli/cli.hpp"
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "agdds/arm_sim/grasp_precheck.hpp"
#include "agdds/arm_sim/grasp_trial.hpp"
#include "agdds/grasp/gripper.hpp"
#include "agdds/grasp/se3_noise.hpp"
#include "agdds/image_io/image_io.hpp"
#include "agdds/inference/grasp_model_file.hpp"
#include "agdds/inference/grasp_sampling.hpp"
#include "agdds/robot/robot_description.hpp"
#include "agdds/splat/thread_pool.hpp"
#include "agdds/arm_sim/arm_world.hpp"
#include "grasp_dataset_io.hpp"
#include "grasp_dataset_scene.hpp"
#include "agdds/grasp_eval/grasp_drawing.hpp"
#include "agdds/grasp_eval/grasp_eval_metrics.hpp"

namespace agdds {
namespace {

using nlohmann::json;
using geometry::Pose;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

std::string format_duration(double s) {
  char buf[32];
  if (s >= 3600) std::snprintf(buf, sizeof(buf), "%dh%02dm", static_cast<int>(s / 3600), static_cast<int>(s / 60) % 60);
  else std::snprintf(buf, sizeof(buf), "%dm%02ds", static_cast<int>(s / 60), static_cast<int>(s) % 60);
  return buf;
}

struct Options {
  std::vector<std::string> models;
  std::vector<std::string> shards = {"data/grasp_dataset"};
  std::string split = "test";
  std::vector<std::string> extra_shards;  ///< every scene record of these counts, whatever its split
  std::string extra_seeds;  ///< FIRST:END or empty
  int extra_steps_per_view = 1000;
  int max_scenes = 0;       ///< 0 = every held-out record
  std::vector<int> views = {2, 3, 4, 5};
  int samples = 128, steps = 100, fit_steps = 50;
  double fit_step_max = inference::LangevinSettings{}.fit_step_max, fit_step_min = inference::LangevinSettings{}.fit_step_min;
  int trials_per_map = 8;   ///< sampled grasps executed per map, besides the best one
  int threads = 2;
  std::uint64_t seed = 1;
  std::string out_dir = "out/grasp_eval";
  std::string export_labels;  ///< shard the executed samples go to as "sampled" records ("" = none)
};

/// One held-out scene: its record, and the arm_sim scene regenerated for trials (null when the
/// regenerated scene does not match the record's pose hash: no trials then).
struct HeldOutScene {
  json record;
  std::unique_ptr<arm_sim::Scene> scene;
  std::unique_ptr<arm_sim::HandClearanceCheck> precheck;
  std::vector<Pose> labelled;
  std::vector<bool> labelled_success;
  std::vector<Pose> successes;
};

/// Accumulated over scenes and maps, for one model.
struct ModelTotals {
  std::string file, head, training_set_hash;
  std::vector<double> label_p;
  std::vector<bool> label_success;
  std::map<int, std::pair<std::vector<double>, std::vector<bool>>> label_by_views;
  std::vector<double> executed_p;
  std::vector<bool> executed_success;
  double angle_acc = 0, trans_acc = 0, angle_rec = 0, trans_rec = 0;
  int distance_maps = 0;
  std::map<int, std::pair<int, int>> best_by_views;  ///< views -> (trials, successes)
  json maps = json::array();
};

/// The shard files of `paths` (grasp_dataset::shard_files). A missing path throws, unless
/// `missing_ok` (extra seeds given): then it is reported and skipped.
std::vector<std::string> shard_files(std::vector<std::string> paths, bool missing_ok) {
  if (missing_ok)
    paths.erase(std::remove_if(paths.begin(), paths.end(),
                               [](const std::string& p) {
                                 if (std::filesystem::exists(p)) return false;
                                 std::fprintf(stderr, "no shard file or folder %s: only the extra seeds are evaluated from it\n",
                                              p.c_str());
                                 return true;
                               }),
                paths.end());
  return grasp_dataset::shard_files(paths);
}


json metric_json(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

class Evaluator {
 public:
  Evaluator(const Options& o, const robot::RobotDescription& robot) : o_(o), robot_(robot), pool_(o.threads) {
    for (const std::string& path : o.models) {
      models_.push_back(inference::load_grasp_model(path));
      ModelTotals t;
      t.file = path;
      t.head = inference::to_string(models_.back().model.architecture().head);
      t.training_set_hash = models_.back().training_set_hash;
      totals_.push_back(std::move(t));
    }
  }

  /// Prepares a scene record for evaluation; false (with a line on stderr) when it is unusable.
  bool add_scene(json record) {
    if (record.value("type", "") != "scene" || record.contains("error") || !record.contains("maps")) return false;
    HeldOutScene s;
    for (const json& g : record.at("grasps")) {
      const Pose p = grasp_dataset::pose_from_json(g.at("world_T_tcp"));
      const bool ok = g.at("outcome").get<std::string>() == "success";
      s.labelled.push_back(p);
      s.labelled_success.push_back(ok);
      if (ok) s.successes.push_back(p);
    }
    const std::uint64_t seed = record.at("seed").get<std::uint64_t>();
    std::fprintf(stderr, "seed %llu: %zu labelled grasps (%zu successes); regenerating the scene for trials\n",
                 (unsigned long long)seed, s.labelled.size(), s.successes.size());
    try {
      auto scene = std::make_unique<arm_sim::Scene>(grasp_dataset::generate_dataset_scene(seed));
      if (std::to_string(scene->pose_hash()) == record.value("pose_hash", std::string())) {
        s.precheck = std::make_unique<arm_sim::HandClearanceCheck>(*scene, robot_, trial_options_);
        s.scene = std::move(scene);
      } else {
        std::fprintf(stderr, "  seed %llu: the regenerated scene differs from the record (pose hash): no trials\n",
                     (unsigned long long)seed);
      }
    } catch (const std::exception& e) {
      std::fprintf(stderr, "  seed %llu: scene not regenerated (%s): no trials\n", (unsigned long long)seed, e.what());
    }
    s.record = std::move(record);
    scenes_.push_back(std::move(s));
    return true;
  }

  void run() {
    int units = 0;
    for (const HeldOutScene& s : scenes_)
      for (const json& m : s.record.at("maps"))
        units += std::count(o_.views.begin(), o_.views.end(), m.at("views").get<int>()) > 0;
    units *= static_cast<int>(models_.size());
    const auto t0 = Clock::now();
    int done = 0;
    for (const HeldOutScene& s : scenes_) {
      const std::uint64_t seed = s.record.at("seed").get<std::uint64_t>();
      json exported = json::array();  // the first model's executed samples, for --export-labels
      for (const json& m : s.record.at("maps")) {
        const int views = m.at("views").get<int>();
        if (!std::count(o_.views.begin(), o_.views.end(), views)) continue;
        const Expected<inference::MapPointSet> points =
            grasp_dataset::scene_points_from_stored_map(grasp_dataset::decode_map_points(m.at("points")));
        for (std::size_t k = 0; k < models_.size(); ++k) {
          const auto t = Clock::now();
          std::string line;
          if (!points) {
            line = "map unusable: " + points.failure().reason;
            totals_[k].maps.push_back({{"seed", seed}, {"views", views}, {"skipped", points.failure().reason}});
          } else {
            line = evaluate_map(s, seed, views, points->points, models_[k].model, totals_[k],
                                k == 0 && !o_.export_labels.empty() ? &exported : nullptr);
          }
          ++done;
          const double elapsed = seconds_since(t0);
          std::fprintf(stderr, "[%d/%d] seed %llu, %d views, %s: %s (%.1f s); %s elapsed, ETA %s\n", done, units,
                       (unsigned long long)seed, views, totals_[k].file.c_str(), line.c_str(), seconds_since(t),
                       format_duration(elapsed).c_str(), format_duration(elapsed / done * (units - done)).c_str());
        }
      }
      if (!exported.empty()) export_scene(s, std::move(exported));
    }
  }

  /// Appends one "sampled" record (the scene's executed samples with their labels) to
  /// --export-labels, after a header on a new file. Training merges them into the scene of the
  /// same seed and pose hash (docs/grasp_model.md, Training).
  void export_scene(const HeldOutScene& s, json grasps) const {
    if (!std::filesystem::exists(o_.export_labels) || std::filesystem::file_size(o_.export_labels) == 0)
      grasp_dataset::append_record(o_.export_labels,
                                   {{"type", "header"}, {"tool", "agdds_eval_grasp_model --export-labels"}, {"format", 1}});
    grasp_dataset::append_record(
        o_.export_labels,
        {{"type", "sampled"}, {"seed", s.record.at("seed")}, {"split", s.record.value("split", "")},
         {"pose_hash", s.record.value("pose_hash", "")}, {"model", totals_[0].file},
         {"model_training_set_hash", totals_[0].training_set_hash},
         {"sampler", {{"samples", o_.samples}, {"steps", o_.steps}, {"fit_steps", o_.fit_steps}, {"seed", o_.seed}}},
         {"grasps", std::move(grasps)}});
  }

  json results() const {
    json rows = json::array();
    for (const ModelTotals& t : totals_) {
      const grasp_eval::Calibration label = grasp_eval::calibrate(t.label_p, t.label_success);
      const grasp_eval::Calibration executed = grasp_eval::calibrate(t.executed_p, t.executed_success);
      json best = json::object(), label_views = json::object();
      for (const auto& [v, ts] : t.best_by_views)
        best[std::to_string(v)] = {{"trials", ts.first}, {"successes", ts.second},
                                   {"rate", metric_json(ts.first ? double(ts.second) / ts.first : NAN)}};
      for (const auto& [v, l] : t.label_by_views)
        label_views[std::to_string(v)] = {{"ap", metric_json(grasp_eval::average_precision(l.first, l.second))},
                                          {"ece", metric_json(grasp_eval::calibrate(l.first, l.second).expected_calibration_error)},
                                          {"count", l.first.size()}};
      const double dm = t.distance_maps;
      rows.push_back({{"model", t.file}, {"head", t.head}, {"training_set_hash", t.training_set_hash},
                      {"label_count", t.label_p.size()},
                      {"label_successes", std::count(t.label_success.begin(), t.label_success.end(), true)},
                      {"label_ap", metric_json(grasp_eval::average_precision(t.label_p, t.label_success))},
                      {"label_ece", metric_json(label.expected_calibration_error)},
                      {"label_by_views", label_views},
                      {"distance_maps", t.distance_maps},
                      {"angle_acc_deg", metric_json(dm ? t.angle_acc / dm : NAN)},
                      {"trans_acc_cm", metric_json(dm ? t.trans_acc / dm : NAN)},
                      {"angle_rec_deg", metric_json(dm ? t.angle_rec / dm : NAN)},
                      {"trans_rec_cm", metric_json(dm ? t.trans_rec / dm : NAN)},
                      {"executed_count", t.executed_p.size()},
                      {"executed_successes", std::count(t.executed_success.begin(), t.executed_success.end(), true)},
                      {"executed_ece", metric_json(executed.expected_calibration_error)},
                      {"best_grasp_by_views", best},
                      {"label_reliability", calibration_json(label)},
                      {"executed_reliability", calibration_json(executed)},
                      {"maps", t.maps}});
    }
    json scenes = json::array();
    for (const HeldOutScene& s : scenes_)
      scenes.push_back({{"seed", s.record.at("seed")}, {"kind", s.record.value("kind", "")},
                        {"objects", s.record.value("objects", 0)}, {"labelled", s.labelled.size()},
                        {"successes", s.successes.size()}, {"trials", s.scene != nullptr}});
    return {{"tool", "agdds_eval_grasp_model"}, {"scenes", scenes}, {"rows", rows}};
  }

  std::vector<std::pair<grasp_eval::Calibration, grasp_eval::Calibration>> calibrations() const {
    std::vector<std::pair<grasp_eval::Calibration, grasp_eval::Calibration>> out;
    for (const ModelTotals& t : totals_)
      out.emplace_back(grasp_eval::calibrate(t.label_p, t.label_success), grasp_eval::calibrate(t.executed_p, t.executed_success));
    return out;
  }

  int scene_count() const { return static_cast<int>(scenes_.size()); }
  /// The training-set hash of the first model: the one whose samples --export-labels writes.
  const std::string& exporting_model_hash() const { return totals_.front().training_set_hash; }

 private:
  static json calibration_json(const grasp_eval::Calibration& c) {
    json bins = json::array();
    for (const auto& b : c.bins) bins.push_back({{"count", b.count}, {"confidence", b.mean_confidence}, {"accuracy", b.accuracy}});
    return bins;
  }

  /// One model on one map; adds to `t` and returns the progress line.
  std::string evaluate_map(const HeldOutScene& s, std::uint64_t seed, int views, const inference::ScenePoints& points,
                           const inference::GraspEnergyModel& model, ModelTotals& t, json* export_to) {
    const inference::ScenePointIndex index = model.make_index(points);
    inference::LangevinSettings ls;
    ls.sample_count = o_.samples;
    ls.annealed_steps = o_.steps;
    ls.fit_steps = o_.fit_steps;
    ls.fit_step_max = o_.fit_step_max, ls.fit_step_min = o_.fit_step_min;
    ls.seed = grasp::sample_stream_seed(o_.seed, seed * 8 + static_cast<std::uint64_t>(views));
    const double sigma = inference::langevin_sigma(ls.min_phase, ls.sigma_base);
    auto to_centre = [&](Pose g) {
      g.translation() -= points.centre_world;
      return g;
    };
    // Labels.
    std::vector<Pose> label_centre;
    for (const Pose& g : s.labelled) label_centre.push_back(to_centre(g));
    const auto label_eval = inference::evaluate_batch(model, index, label_centre, sigma, false, pool_);
    auto& by_views = t.label_by_views[views];
    for (std::size_t i = 0; i < label_eval.size(); ++i) {
      t.label_p.push_back(label_eval[i].head.p_success);
      t.label_success.push_back(s.labelled_success[i]);
      by_views.first.push_back(label_eval[i].head.p_success);
      by_views.second.push_back(s.labelled_success[i]);
    }
    // Samples.
    const inference::LangevinResult sampled = inference::sample_grasps(model, index, ls, pool_);
    const auto sample_eval = inference::evaluate_batch(model, index, sampled.grasps, sigma, false, pool_);
    std::vector<Pose> samples_world;
    for (Pose g : sampled.grasps) {
      g.translation() += points.centre_world;
      samples_world.push_back(g);
    }
    json map = {{"seed", seed}, {"views", views}, {"labelled", s.labelled.size()}, {"samples", samples_world.size()}};
    char buf[256];
    std::string line;
    if (!s.successes.empty()) {
      const auto acc = grasp_eval::mean_nearest_distance(samples_world, s.successes);
      const auto rec = grasp_eval::mean_nearest_distance(s.successes, samples_world);
      t.angle_acc += acc.angle_deg, t.trans_acc += acc.translation_cm;
      t.angle_rec += rec.angle_deg, t.trans_rec += rec.translation_cm;
      ++t.distance_maps;
      map["angle_acc_deg"] = acc.angle_deg, map["trans_acc_cm"] = acc.translation_cm;
      map["angle_rec_deg"] = rec.angle_deg, map["trans_rec_cm"] = rec.translation_cm;
      std::snprintf(buf, sizeof(buf), "acc %.1f deg %.1f cm, rec %.1f deg %.1f cm", acc.angle_deg, acc.translation_cm,
                    rec.angle_deg, rec.translation_cm);
      line = buf;
    } else {
      line = "no successful label";
    }
    // Trials: every (N / trials)-th sample (the samples are i.i.d., so this is an unbiased subset) and the best.
    if (s.scene && !samples_world.empty()) {
      int best = 0;
      for (std::size_t i = 1; i < sample_eval.size(); ++i)
        if (sample_eval[i].head.p_success > sample_eval[best].head.p_success) best = static_cast<int>(i);
      std::vector<int> chosen;
      const int n = static_cast<int>(samples_world.size()), k = std::min(o_.trials_per_map, n);
      for (int j = 0; j < k; ++j) chosen.push_back(static_cast<int>(static_cast<long>(j) * n / k));
      std::map<int, bool> outcome;
      auto execute = [&](int i) {
        if (!outcome.count(i)) {
          json label = trial_label(s, samples_world[i]);
          outcome[i] = label.at("outcome") == "success";
          if (export_to) {
            label["views"] = views, label["p_success"] = sample_eval[i].head.p_success;
            export_to->push_back(std::move(label));
          }
        }
        return outcome[i];
      };
      int successes = 0;
      for (int i : chosen) {
        const bool ok = execute(i);
        successes += ok;
        t.executed_p.push_back(sample_eval[i].head.p_success);
        t.executed_success.push_back(ok);
      }
      const bool best_ok = execute(best);
      auto& b = t.best_by_views[views];
      ++b.first;
      b.second += best_ok;
      map["executed"] = k, map["executed_successes"] = successes;
      map["best_p_success"] = sample_eval[best].head.p_success, map["best_succeeded"] = best_ok;
      std::snprintf(buf, sizeof(buf), "; executed %d/%d, best (p_S %.2f) %s", successes, k,
                    sample_eval[best].head.p_success, best_ok ? "succeeded" : "failed");
      line += buf;
    }
    t.maps.push_back(map);
    return line;
  }

  /// The executed sample as a dataset label: the hand pre-check, then the floating trial.
  json trial_label(const HeldOutScene& s, const Pose& world_T_tcp) const {
    // The model predicts no width: the hand opens fully, as for the dataset's random grasps.
    const arm_sim::GraspCandidate c{world_T_tcp, 2 * arm_sim::kFingerStrokeM};
    json g = {{"source", "sampled"}, {"world_T_tcp", grasp_dataset::pose_json(world_T_tcp)}, {"opening_m", c.opening_m}};
    const arm_sim::GraspLabel label = arm_sim::label_grasp(*s.scene, robot_, *s.precheck, trial_options_, c);
    g["by"] = label.trial ? "physics" : "precheck";
    g["outcome"] = arm_sim::outcome_name(label.outcome);
    if (!label.trial) g["detail"] = label.blocked;
    return g;
  }

  const Options& o_;
  const robot::RobotDescription& robot_;
  const arm_sim::GraspTrialOptions trial_options_;
  splat::ThreadPool pool_;
  std::vector<inference::GraspModelFile> models_;
  std::vector<ModelTotals> totals_;
  std::vector<HeldOutScene> scenes_;
};

std::string cell(const json& v, const char* format) {
  if (v.is_null()) return "-";
  char buf[32];
  std::snprintf(buf, sizeof(buf), format, v.get<double>());
  return buf;
}

std::string markdown(const json& r, const Options& o, double seconds) {
  std::string md = "# Grasp model evaluation\n\n";
  char buf[512];
  std::snprintf(buf, sizeof(buf),
                "%zu held-out scenes (split \"%s\" of the shards%s%s), maps after %s views; %d sampled grasps per map (%d + %d "
                "Langevin steps), %d of them and the best executed per map (floating trial after the hand pre-check); "
                "seed %llu; %.0f s.\n\n",
                r.at("scenes").size(), o.split.c_str(), o.extra_shards.empty() ? "" : ", every scene of the extra shards",
                o.extra_seeds.empty() ? "" : (", extra seeds " + o.extra_seeds).c_str(),
                [&] {
                  std::string v;
                  for (int x : o.views) v += (v.empty() ? "" : ",") + std::to_string(x);
                  return v;
                }().c_str(),
                o.samples, o.steps, o.fit_steps, o.trials_per_map, (unsigned long long)o.seed, seconds);
  md += buf;
  md += "| model | head | (map, label) pairs (successes) | AP | ECE labels | Ang acc. (deg) | Trans acc. (cm) | Ang rec. (deg) | "
        "Trans rec. (cm) | executed (successes) | ECE executed |\n|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const json& row : r.at("rows")) {
    std::snprintf(buf, sizeof(buf), "| %s | %s | %d (%d) | %s | %s | %s | %s | %s | %s | %d (%d) | %s |\n",
                  row.at("model").get<std::string>().c_str(), row.at("head").get<std::string>().c_str(),
                  row.at("label_count").get<int>(), row.at("label_successes").get<int>(),
                  cell(row.at("label_ap"), "%.4f").c_str(), cell(row.at("label_ece"), "%.3f").c_str(),
                  cell(row.at("angle_acc_deg"), "%.1f").c_str(), cell(row.at("trans_acc_cm"), "%.2f").c_str(),
                  cell(row.at("angle_rec_deg"), "%.1f").c_str(), cell(row.at("trans_rec_cm"), "%.2f").c_str(),
                  row.at("executed_count").get<int>(), row.at("executed_successes").get<int>(),
                  cell(row.at("executed_ece"), "%.3f").c_str());
    md += buf;
  }
  md += "\nHighest-p_S sampled grasp, floating trial, by number of views (successes / trials):\n\n| model |";
  for (int v : o.views) md += " " + std::to_string(v) + " views |";
  md += "\n|---|";
  for (std::size_t i = 0; i < o.views.size(); ++i) md += "---|";
  md += "\n";
  for (const json& row : r.at("rows")) {
    md += "| " + row.at("model").get<std::string>() + " |";
    for (int v : o.views) {
      const json& b = row.at("best_grasp_by_views");
      const std::string key = std::to_string(v);
      if (!b.contains(key)) {
        md += " - |";
        continue;
      }
      std::snprintf(buf, sizeof(buf), " %d/%d (%s) |", b[key].at("successes").get<int>(), b[key].at("trials").get<int>(),
                    cell(b[key].at("rate"), "%.2f").c_str());
      md += buf;
    }
    md += "\n";
  }
  md += "\nAP: average precision of p_S with the labelled successes as positives (drops and failures, pre-check "
        "failures included, as negatives), over every (map, labelled grasp) pair. ECE: 15 equal bins, "
        "sum_b |B_b|/n |acc - conf|. Ang/Trans: acc. = mean over samples of the distance to the nearest successful "
        "label, rec. = mean over successful labels of the distance to the nearest sample (each metric minimised on "
        "its own, the angle up to the half turn about the approach axis), averaged over maps with a successful "
        "label.\n";
  return md;
}

int run(int argc, char** argv) {
  agdds::cli::App app{"Evaluate grasp-model weights on held-out scenes: AP, ECE, Ang/Trans acc./rec., executed ECE, best-grasp success"};
  Options o;
  bool quick = false;
  app.add_option("--model", o.models, "weights file (repeat: one row each)")->check(agdds::cli::ExistingFile);
  std::string random_model, random_head = "unnormalized";
  std::uint64_t random_seed = 1;
  app.add_option("--write-random-model", random_model,
                 "write a randomly initialised weights file (default architecture, --random-head, --random-seed) and exit");
  app.add_option("--random-head", random_head, "head of --write-random-model")->check(agdds::cli::IsMember({"unnormalized", "normalized"}));
  app.add_option("--random-seed", random_seed, "initialisation seed of --write-random-model");
  app.add_option("--shards", o.shards, "shard files or folders of shard_*.zst (read only)");
  app.add_option("--split", o.split, "records of this split are evaluated");
  app.add_option("--max-scenes", o.max_scenes, "at most this many shard scenes, in seed order (0 = all)")->check(agdds::cli::Range(0, 1000000));
  app.add_option("--extra-shards", o.extra_shards,
                 "shards of scenes generated apart from the training set (agdds_grasp_dataset --seeds 1000000:...): every record counts");
  app.add_option("--extra-seeds", o.extra_seeds, "also scenes FIRST:END generated now (use seeds never trained on, e.g. 1000000:1000004)");
  app.add_option("--extra-steps-per-view", o.extra_steps_per_view, "mapping steps per view for the extra scenes")->check(agdds::cli::Range(1, 100000));
  app.add_option("--views", o.views, "maps after these numbers of views")->delimiter(',')->check(agdds::cli::Range(2, 5));
  app.add_option("--samples", o.samples, "Langevin grasps per map")->check(agdds::cli::Range(1, 100000));
  app.add_option("--steps", o.steps, "annealed Langevin steps")->check(agdds::cli::Range(1, 100000));
  app.add_option("--fit-steps", o.fit_steps, "noise-free fit steps")->check(agdds::cli::Range(0, 100000));
  app.add_option("--fit-step-max", o.fit_step_max, "largest step c of the fit phase (its first)")->check(agdds::cli::Range(0.0, 10.0))->capture_default_str();
  app.add_option("--fit-step-min", o.fit_step_min, "smallest step c of the fit phase")->check(agdds::cli::Range(0.0, 10.0))->capture_default_str();
  app.add_option("--export-labels", o.export_labels,
                 "append the first model's executed samples, labelled by the trial, to this shard as \"sampled\" records "
                 "(extra training data: agdds_train_grasp_model --data ... FILE); a rerun skips the scenes this model already "
                 "exported there");
  app.add_option("--trials-per-map", o.trials_per_map, "sampled grasps executed per map (the best is executed as well)")->check(agdds::cli::Range(0, 100000));
  app.add_option("--threads", o.threads, "threads (results do not depend on it)")->check(agdds::cli::Range(1, 64));
  app.add_option("--seed", o.seed, "sampling seed");
  app.add_option("--out-dir", o.out_dir, "eval.json, eval.md, reliability.png go here");
  app.add_flag("--quick", quick, "about a minute: 2 scenes, 32 samples, 40 + 20 steps, 4 trials per map (unless given)");
  AGDDS_CLI_PARSE(app, argc, argv);
  if (quick) {
    if (!app.count("--max-scenes")) o.max_scenes = 2;
    if (!app.count("--samples")) o.samples = 32;
    if (!app.count("--steps")) o.steps = 40;
    if (!app.count("--fit-steps")) o.fit_steps = 20;
    if (!app.count("--trials-per-map")) o.trials_per_map = 4;
  }
  if (!random_model.empty()) {
    inference::GraspEnergyArchitecture arch;
    arch.head = random_head == "normalized" ? inference::ProbabilityHead::kNormalized : inference::ProbabilityHead::kUnnormalized;
    inference::save_grasp_model(random_model, inference::GraspEnergyModel(arch, random_seed), "untrained",
                                "agdds_eval_grasp_model --write-random-model " + random_model + " --random-head " + random_head +
                                    " --random-seed " + std::to_string(random_seed));
    std::printf("wrote %s (untrained, %s head, seed %llu)\n", random_model.c_str(), random_head.c_str(),
                (unsigned long long)random_seed);
    return 0;
  }
  if (o.models.empty()) throw std::runtime_error("give at least one --model (or --write-random-model)");
  const auto t0 = Clock::now();
  const std::string urdf = std::string(AGDDS_ARM_SIM_MODELS_DIR) + "/panda_like.urdf";
  const robot::RobotDescription robot = robot::parse_urdf_file(urdf);
  Evaluator evaluator(o, robot);

  std::set<std::uint64_t> seen;
  // --export-labels resumes: a scene whose samples this model (same training-set hash) already
  // exported to the file is skipped, so a stopped run continues (and its figures cover the scenes
  // it ran). The file is cut back to its last complete record first.
  std::set<std::pair<std::uint64_t, std::string>> exported;
  if (!o.export_labels.empty() && std::filesystem::exists(o.export_labels))
    for (const json& rec : grasp_dataset::read_shard(o.export_labels, /*repair=*/true))
      if (rec.value("type", "") == "sampled" && rec.value("model_training_set_hash", "") == evaluator.exporting_model_hash())
        exported.insert({rec.at("seed").get<std::uint64_t>(), rec.value("pose_hash", "")});
  int already_exported = 0;
  auto take = [&](json& rec) {
    if (!seen.insert(rec.at("seed").get<std::uint64_t>()).second) return 0;
    if (exported.count({rec.at("seed").get<std::uint64_t>(), rec.value("pose_hash", "")})) {
      ++already_exported;
      return 0;
    }
    return evaluator.add_scene(std::move(rec)) ? 1 : 0;
  };
  int from_shards = 0;
  for (const std::string& file : shard_files(o.shards, !o.extra_seeds.empty())) {
    for (json& rec : grasp_dataset::read_shard(file)) {
      if (o.max_scenes && from_shards >= o.max_scenes) break;
      if (rec.value("type", "") != "scene" || rec.value("split", "") != o.split) continue;
      from_shards += take(rec);
    }
  }
  std::fprintf(stderr, "%d %s scenes from the shards\n", from_shards, o.split.c_str());
  int from_extra_shards = 0;
  for (const std::string& file : shard_files(o.extra_shards, false))
    for (json& rec : grasp_dataset::read_shard(file))
      if (rec.value("type", "") == "scene") from_extra_shards += take(rec);
  if (!o.extra_shards.empty()) std::fprintf(stderr, "%d scenes from the extra shards\n", from_extra_shards);
  if (!o.extra_seeds.empty()) {
    std::uint64_t first = 0, end = 0;
    if (std::sscanf(o.extra_seeds.c_str(), "%lu:%lu", &first, &end) != 2 || end <= first)
      throw std::runtime_error("--extra-seeds must be FIRST:END with END > FIRST");
    arm_sim::WorldConfig wc;
    wc.urdf_path = urdf;
    arm_sim::ArmWorld world(wc);
    grasp_dataset::SceneSettings ss;
    ss.steps_per_view = o.extra_steps_per_view;
    ss.threads = o.threads;
    for (std::uint64_t seed = first; seed < end; ++seed) {
      std::fprintf(stderr, "extra scene %llu (%llu of %llu)\n", (unsigned long long)seed,
                   (unsigned long long)(seed - first + 1), (unsigned long long)(end - first));
      try {
        evaluator.add_scene(grasp_dataset::generate_scene_record(seed, ss, robot, world));
      } catch (const std::exception& e) {
        std::fprintf(stderr, "  seed %llu skipped: %s\n", (unsigned long long)seed, e.what());
      }
    }
  }
  if (already_exported > 0)
    std::fprintf(stderr, "%d scenes skipped: their samples by this model are already in %s\n", already_exported,
                 o.export_labels.c_str());
  if (evaluator.scene_count() == 0 && already_exported > 0) {
    std::printf("every scene's samples are already in %s: nothing to do\n", o.export_labels.c_str());
    return 0;
  }
  if (evaluator.scene_count() == 0) throw std::runtime_error("no held-out scene to evaluate");
  evaluator.run();

  const json r = evaluator.results();
  std::filesystem::create_directories(o.out_dir);
  std::ofstream(o.out_dir + "/eval.json") << r.dump(2) << "\n";
  std::ofstream(o.out_dir + "/eval.md") << markdown(r, o, seconds_since(t0));
  std::vector<image_io::RgbImage> rows;
  const auto cal = evaluator.calibrations();
  for (std::size_t k = 0; k < cal.size(); ++k) {
    std::string name = std::filesystem::path(o.models[k]).stem().string();
    if (name.size() > 24) name = name.substr(0, 22) + "..";
    name += " (" + r["rows"][k]["head"].get<std::string>() + ")";
    rows.push_back(image_io::hstack({grasp_eval::draw_reliability_diagram(cal[k].first, name + ": labels"),
                                     grasp_eval::draw_reliability_diagram(cal[k].second, name + ": executed")}));
  }
  image_io::write_png(o.out_dir + "/reliability.png", image_io::vstack(rows));
  std::printf("%s", markdown(r, o, seconds_since(t0)).c_str());
  std::printf("\nwrote %s/eval.json, eval.md, reliability.png\n", o.out_dir.c_str());
  return 0;
}

}  // namespace
}  // namespace agdds

int main(int argc, char** argv) {
  try {
    return agdds::run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "agdds_eval_grasp_model: %s\n", e.what());
    return 1;
  }
}
