// agdds_train_grasp_model: trains the grasp energy model on the grasp dataset's shards
// (docs/grasp_model.md, Training) and writes the versioned weights file with the training-set hash
// and this command line. With --checkpoint, the state is saved after every epoch and a rerun of
// the same command continues where the last one stopped (bitwise the same result).
#include "agdds/cli/cli.hpp"
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "agdds/inference/grasp_model_file.hpp"
#include "agdds/splat/thread_pool.hpp"
#include "grasp_training.hpp"
#include "grasp_training_data.hpp"
#include "loss_curve_png.hpp"

using namespace agdds;
using namespace agdds::grasp_training;

namespace {

std::string format_duration(double seconds) {
  const long s = static_cast<long>(seconds + 0.5);
  char text[32];
  if (s >= 3600) std::snprintf(text, sizeof text, "%ldh%02ldm", s / 3600, (s / 60) % 60);
  else if (s >= 60) std::snprintf(text, sizeof text, "%ldm%02lds", s / 60, s % 60);
  else std::snprintf(text, sizeof text, "%lds", s);
  return text;
}

}  // namespace

int main(int argc, char** argv) {
  agdds::cli::App app{"Train the grasp energy model (dual denoising score matching + dual AP loss) on grasp dataset shards"};
  std::vector<std::string> data_paths;
  std::string out_path, checkpoint_path, curves_path, history_path;
  TrainingSettings settings;
  TrainingDataSettings data_settings;
  inference::GraspEnergyArchitecture architecture;
  int threads = 2;
  std::string head = "unnormalized";
  app.add_option("--data", data_paths, "shard files or directories of shard_*.zst")->required();
  app.add_option("--out", out_path, "weights file to write")->required();
  app.add_option("--checkpoint", checkpoint_path, "checkpoint file: saved after every epoch, resumed from when present");
  app.add_option("--curves", curves_path, "loss-curve PNG to write (after every epoch)");
  app.add_option("--history", history_path, "per-epoch figures as JSON");
  app.add_option("--epochs", settings.epochs, "epochs")->capture_default_str();
  app.add_option("--batch", settings.batch_size, "items (grasp x map) per step")->capture_default_str();
  app.add_option("--learning-rate", settings.learning_rate, "Adam learning rate")->capture_default_str();
  app.add_option("--decay-every", settings.decay_every_epochs, "halve the learning rate every N epochs (0 = never)")->capture_default_str();
  app.add_option("--score-weight", settings.score_matching_weight, "weight of the score-matching loss")->capture_default_str();
  app.add_option("--ap-weight", settings.average_precision_weight, "weight of the AP loss")->capture_default_str();
  app.add_option("--seed", settings.seed, "seed of the initialisation and every draw")->capture_default_str();
  app.add_option("--max-validation-items", settings.max_validation_items, "cap on validation items (0 = all)")->capture_default_str();
  std::string seed_ranges;
  app.add_option("--seeds", seed_ranges, "use only these scene seeds, e.g. 0-10,25-28 (default: every scene)");
  app.add_option("--yaw-copies", data_settings.yaw_copies, "maps turned about the vertical for augmentation (1 = none)")->check(agdds::cli::Range(1, 64))->capture_default_str();
  app.add_option("--empty-grasp-negatives", data_settings.empty_grasp_negatives,
                 "failures added per scene without physics: labelled grasps moved off the target until their fingers "
                 "hold no target point of any map (0 = none)")
      ->check(agdds::cli::Range(0, 10000))->capture_default_str();
  app.add_option("--empty-grasp-margin-m", data_settings.empty_grasp_margin_m,
                 "how far from the fingers' sweep every target point must stay for such a negative")
      ->check(agdds::cli::Range(0.0, 0.1))->capture_default_str();
  app.add_option("--hidden-units", architecture.hidden_units, "hidden units of both layers")->capture_default_str();
  app.add_option("--pose-feature-scale", architecture.pose_feature_scale_m,
                 "the TCP offset from the target centre enters as t / this, in metres (0 = not an input)")
      ->check(agdds::cli::Range(0.0, 10.0))->capture_default_str();
  app.add_flag("--gravity-features", architecture.gravity_features,
               "the closing axis's tilt and the target's height above the table as inputs");
  app.add_option("--head", head, "unnormalized or normalized")->check(agdds::cli::IsMember({"unnormalized", "normalized"}))->capture_default_str();
  app.add_option("--threads", threads, "threads (results do not depend on it)")->check(agdds::cli::Range(1, 256))->capture_default_str();
  AGDDS_CLI_PARSE(app, argc, argv);
  architecture.head = head == "normalized" ? inference::ProbabilityHead::kNormalized : inference::ProbabilityHead::kUnnormalized;

  std::string command_line;
  for (int i = 0; i < argc; ++i) command_line += (i ? " " : "") + std::string(i == 0 ? "agdds_train_grasp_model" : argv[i]);

  try {
    settings.validate();
    if (!seed_ranges.empty()) data_settings.seed_ranges = parse_seed_ranges(seed_ranges);
    std::vector<std::string> shards;
    for (const std::string& p : data_paths) {
      if (std::filesystem::is_directory(p)) {
        for (const std::string& s : list_shards(p)) shards.push_back(s);
      } else {
        shards.push_back(p);
      }
    }
    if (shards.empty()) throw std::runtime_error("no shard files in --data");
    inference::GraspEnergyModel model(architecture, settings.seed);
    const auto load_start = std::chrono::steady_clock::now();
    const TrainingData data = load_training_data(shards, data_settings, model);
    const double load_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - load_start).count();
    std::printf("data: %zu shards, %zu scenes (train %d, validation %d, test %d), %s, loaded in %.1f s\n", shards.size(),
                data.scenes.size(), data.scene_count(Split::kTrain), data.scene_count(Split::kValidation),
                data.scene_count(Split::kTest), data.hash.c_str(), load_s);
    std::printf("  seeds %s\n", format_seed_ranges(data.seeds).c_str());
    for (Split s : {Split::kTrain, Split::kValidation, Split::kTest})
      std::printf("  %-10s grasps %d (successes %d), items (grasp x map) %zu\n", to_string(s), data.grasp_count(s),
                  data.success_count(s), data.items(s).size());
    std::printf("  skipped: %d error records, %d maps refused by the extraction, %d scenes without a usable map\n",
                data.skipped_error_records, data.skipped_maps, data.skipped_scenes);
    if (data.sampled_grasps || data.skipped_sampled_records)
      std::printf("  sampled grasps (the model's own, labelled by the trial): %d merged into their scenes, %d records "
                  "without a matching scene\n", data.sampled_grasps, data.skipped_sampled_records);
    std::printf("  labels whose fingers hold no target point of any map: %d (successes %d); empty-grasp negatives "
                "added: %d\n", data.empty_labels, data.empty_label_successes, data.empty_grasp_negatives);
    std::fflush(stdout);

    GraspTrainer trainer(settings, data, std::move(model));
    if (!checkpoint_path.empty() && std::filesystem::exists(checkpoint_path)) {
      trainer.load_checkpoint(checkpoint_path);
      std::printf("resumed from %s after epoch %d\n", checkpoint_path.c_str(), trainer.epochs_done());
    }
    splat::ThreadPool pool(threads);
    const auto train_start = std::chrono::steady_clock::now();
    int epochs_this_run = 0;
    while (!trainer.finished()) {
      const EpochRecord r = trainer.run_epoch(pool);
      ++epochs_this_run;
      const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - train_start).count();
      const double eta = elapsed / epochs_this_run * (settings.epochs - trainer.epochs_done());
      std::printf("epoch %d/%d  loss %.4f (score matching %.3f, AP %.4f)  validation AP_S %.4f AP_F %.4f ECE_S %.4f  "
                  "%.1f s  ETA %s\n",
                  r.epoch, settings.epochs, r.loss, r.score_matching_loss, r.average_precision_loss, r.validation_ap_success,
                  r.validation_ap_failure, r.validation_ece_success, r.seconds, format_duration(eta).c_str());
      std::fflush(stdout);
      if (!checkpoint_path.empty()) trainer.save_checkpoint(checkpoint_path);
      if (!curves_path.empty())
        write_loss_curves_png(curves_path, trainer.history(),
                              "agdds_train_grasp_model: " + std::to_string(data.grasp_count(Split::kTrain)) + " train grasps, " +
                                  std::to_string(data.scene_count(Split::kTrain)) + " train scenes, " + data.hash);
    }
    const double train_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - train_start).count();
    // The final model on the validation items, split by the number of views fused into the map.
    nlohmann::json per_views = nlohmann::json::array();
    const std::vector<TrainingItem> validation = data.items(Split::kValidation);
    for (int views = 2; views <= 5; ++views) {
      std::vector<TrainingItem> subset;
      for (const TrainingItem& it : validation)
        if (data.scenes[it.scene].maps[it.map].view_count == views) subset.push_back(it);
      if (subset.empty()) continue;
      const ValidationFigures f = validate_model(trainer.model(), data, subset, noise_sigma(settings.validation_k), pool);
      std::printf("validation after %d views: %d items, success rate %.3f, mean p_S %.3f, AP_S %.4f, ECE_S %.4f, AP_F %.4f\n",
                  views, f.item_count, f.success_rate, f.mean_p_success, f.ap_success, f.ece_success, f.ap_failure);
      per_views.push_back({{"views", views}, {"items", f.item_count}, {"success_rate", f.success_rate},
                           {"mean_p_success", f.mean_p_success}, {"ap_success", f.ap_success},
                           {"ece_success", f.ece_success}, {"ap_failure", f.ap_failure}});
    }
    const ValidationFigures all = validate_model(trainer.model(), data, validation, noise_sigma(settings.validation_k), pool);
    std::printf("validation, all maps: %d items, success rate %.3f, mean p_S %.3f, AP_S %.4f, ECE_S %.4f, AP_F %.4f\n",
                all.item_count, all.success_rate, all.mean_p_success, all.ap_success, all.ece_success, all.ap_failure);
    inference::save_grasp_model(out_path, trainer.model(), data.hash, command_line);
    if (!history_path.empty()) {
      nlohmann::json h = nlohmann::json::array();
      for (const EpochRecord& r : trainer.history())
        h.push_back({{"epoch", r.epoch}, {"loss", r.loss}, {"score_matching_loss", r.score_matching_loss},
                     {"average_precision_loss", r.average_precision_loss}, {"validation_ap_success", r.validation_ap_success},
                     {"validation_ap_failure", r.validation_ap_failure}, {"validation_ece_success", r.validation_ece_success},
                     {"seconds", r.seconds}});
      std::ofstream(history_path) << nlohmann::json{{"training_set_hash", data.hash}, {"command_line", command_line},
                                                    {"seeds", format_seed_ranges(data.seeds)},
                                                    {"train_grasps", data.grasp_count(Split::kTrain)},
                                                    {"train_successes", data.success_count(Split::kTrain)},
                                                    {"validation_grasps", data.grasp_count(Split::kValidation)},
                                                    {"validation_successes", data.success_count(Split::kValidation)},
                                                    {"train_seconds_this_run", train_s}, {"threads", threads},
                                                    {"validation_by_views", per_views},
                                                    {"epochs", h}}.dump(1)
                                  << '\n';
    }
    std::printf("wrote %s (%d parameters, log-temperature %.4f); %d epochs in this run took %s (%.1f s)\n", out_path.c_str(),
                trainer.model().parameter_count(), trainer.model().log_temperature(), epochs_this_run,
                format_duration(train_s).c_str(), train_s);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "agdds_train_grasp_model: %s\n", e.what());
    return 1;
  }
  return 0;
}
