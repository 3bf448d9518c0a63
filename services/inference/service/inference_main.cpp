// inference_service: the calibrated grasp model as a DDS service (grasp sets and entropy gradients).
#include "agdds/dds/cli.hpp"
#include "agdds/dds/service_runtime.hpp"
#include "agdds/dds/shutdown.hpp"
#include "inference_adapter.hpp"

int main(int argc, char** argv) {
  agdds::dds::install_shutdown_signals();
  agdds::cli::App app{"inference: samples grasps from the calibrated energy-based grasp model over DDS"};
  agdds::dds::DdsOptions dds_options;
  agdds::dds::add_dds_cli_options(app, dds_options);
  agdds::inference::InferenceServiceConfig config;
  config.model_path = std::string(AGDDS_INFERENCE_MODELS_DIR) + "/grasp_model.agdds-grasp-model";
  app.add_option("--model", config.model_path, "grasp model weights file");
  app.add_option("--threads", config.threads, "sampling threads")->check(agdds::cli::Range(1, 64));
  app.add_option("--wait-s", config.wait_s, "how long a request waits for its map to arrive before it is refused")
      ->check(agdds::cli::Range(0.0, 600.0))->capture_default_str();
  AGDDS_CLI_PARSE(app, argc, argv);
  agdds::dds::setup_logging("inference", dds_options.log_level);
  try {
    agdds::dds::ServiceRuntime runtime("inference", dds_options);
    agdds::inference::InferenceAdapter adapter(runtime, config);
    return runtime.run();
  } catch (const std::exception& e) {
    spdlog::critical("inference failed to start: {}", e.what());
    return 1;
  }
}
