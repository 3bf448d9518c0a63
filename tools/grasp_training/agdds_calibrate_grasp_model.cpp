// agdds_calibrate_grasp_model: fits the p_S readout of a trained weights file to the model's own
// executed samples ("sampled" records written by agdds_eval_grasp_model --export-labels, on
// scenes it was not trained on: the validation split by default) and writes the weights file
// again with that calibration (docs/grasp_model.md, Calibration). The weights, the training-set
// hash and the sampling energies are unchanged; p_S and the grasp entropy use the calibration.
#include "agdds/cli/cli.hpp"
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "agdds/grasp_eval/grasp_eval_metrics.hpp"
#include "agdds/inference/grasp_model_file.hpp"
#include "grasp_dataset_io.hpp"
#include "probability_calibration.hpp"

using namespace agdds;
using nlohmann::json;

int main(int argc, char** argv) {
  agdds::cli::App app{"Fit the grasp model's p_S readout to its own executed samples (Platt scaling) and write the calibrated weights file"};
  std::string model_path, out_path, split = "validation";
  std::vector<std::string> sampled_paths;
  app.add_option("--model", model_path, "weights file without a calibration")->required()->check(agdds::cli::ExistingFile);
  app.add_option("--sampled", sampled_paths, "files or folders of sampled records (agdds_eval_grasp_model --export-labels)")->required();
  app.add_option("--split", split, "use the records of this split only ('any': every record)");
  app.add_option("--out", out_path, "calibrated weights file to write")->required();
  AGDDS_CLI_PARSE(app, argc, argv);
  std::string command_line;
  for (int i = 0; i < argc; ++i) command_line += (i ? " " : "") + std::string(i == 0 ? "agdds_calibrate_grasp_model" : argv[i]);

  inference::GraspModelFile file = inference::load_grasp_model(model_path);
  if (!file.model.calibration().identity())
    throw std::runtime_error(model_path + " already has a calibration: give the weights file it was fitted to");
  std::vector<double> p;
  std::vector<bool> ok;
  int records = 0, other_model = 0, other_split = 0;
  for (const std::string& f : grasp_dataset::shard_files(sampled_paths))
    for (const json& rec : grasp_dataset::read_shard(f)) {
      if (rec.value("type", "") != "sampled") continue;
      if (rec.value("model_training_set_hash", "") != file.training_set_hash) {
        ++other_model;
        continue;
      }
      if (split != "any" && rec.value("split", "") != split) {
        ++other_split;
        continue;
      }
      ++records;
      for (const json& g : rec.at("grasps")) {
        p.push_back(g.at("p_success").get<double>());
        ok.push_back(g.at("outcome").get<std::string>() == "success");
      }
    }
  std::printf("%d sampled records of this model (training set %s, split %s): %zu executed samples, %zu successes; "
              "skipped %d of other models, %d of other splits\n",
              records, file.training_set_hash.c_str(), split.c_str(), p.size(),
              static_cast<std::size_t>(std::count(ok.begin(), ok.end(), true)), other_model, other_split);
  const grasp_training::CalibrationFit fit = grasp_training::fit_probability_calibration(p, ok);
  std::vector<double> calibrated(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) calibrated[i] = grasp_training::apply_calibration(fit.calibration, p[i]);
  auto mean = [](const std::vector<double>& v) {
    double s = 0;
    for (double x : v) s += x;
    return s / static_cast<double>(v.size());
  };
  const double rate = static_cast<double>(std::count(ok.begin(), ok.end(), true)) / static_cast<double>(ok.size());
  std::printf("before: mean p_S %.3f (success rate %.3f), ECE %.3f, log loss %.4f\n", mean(p), rate,
              grasp_eval::calibrate(p, ok).expected_calibration_error, fit.log_loss_before);
  std::printf("after:  mean p_S %.3f, ECE %.3f, log loss %.4f (on the same samples; scale %.4f, bias %.4f, %d Newton steps)\n",
              mean(calibrated), grasp_eval::calibrate(calibrated, ok).expected_calibration_error, fit.log_loss_after,
              fit.calibration.scale, fit.calibration.bias, fit.iterations);
  inference::ProbabilityCalibration cal = fit.calibration;
  cal.fitted_on = std::to_string(p.size()) + " executed samples of split " + split + " (" + std::to_string(records) + " scenes)";
  file.model.set_calibration(cal);
  inference::save_grasp_model(out_path, file.model, file.training_set_hash, file.command_line + " && " + command_line);
  std::printf("wrote %s\n", out_path.c_str());
  return 0;
}
