#include "inference_adapter.hpp"

#include <spdlog/spdlog.h>

#include "agdds/dds/time.hpp"
#include "agdds/msg_convert/convert.hpp"
#include "agdds/msg_convert/map_convert.hpp"

namespace agdds::inference {

InferenceAdapter::InferenceAdapter(dds::ServiceRuntime& runtime, const InferenceServiceConfig& config)
    : config_(config),
      inference_(load_grasp_model(config.model_path), config.points, config.threads),
      maps_(config.maps_per_episode),
      gradient_writer_(runtime.node(), dds::topics::entropy_gradient()) {
  spdlog::info("grasp model {} ({} parameters, trained on {})", config.model_path,
               inference_.model().model.parameter_count(), inference_.model().training_set_hash);
  runtime.describe_with([this] { return describe(); });
  runtime.subscribe<msg::GaussianMap>(dds::topics::gaussian_map(), [this](const msg::GaussianMap& m) {
    if (const std::string why = msg_convert::validate_gaussian_map(m); !why.empty()) {
      spdlog::warn("map v{} of episode '{}' ignored: {}", m.map_version(), m.episode_id().to_string(), why);
      return;
    }
    maps_.add(m);
  });
  runtime.serve<msg::GraspSampleRequest, msg::GraspSet>(
      dds::topics::grasp_sample_request(), dds::topics::grasp_sample_reply(),
      [this](const msg::GraspSampleRequest& r) { return on_sample(r); });
}

nlohmann::json InferenceAdapter::describe() const {
  const auto& a = inference_.model().model.architecture();
  return {{"model", config_.model_path},
          {"training_set_hash", inference_.model().training_set_hash},
          {"head", a.head == ProbabilityHead::kUnnormalized ? "unnormalized" : "normalized"},
          {"parameters", inference_.model().model.parameter_count()},
          {"threads", config_.threads},
          {"max_grasps", kMaxGraspsPerRequest}};
}

Expected<msg::GraspSet> InferenceAdapter::on_sample(const msg::GraspSampleRequest& req) {
  const std::string episode = req.episode_id().to_string();
  if (episode.empty()) return Failure::invalid_argument("episode_id is empty");
  const auto wait = std::chrono::milliseconds(static_cast<std::int64_t>(config_.wait_s * 1000));
  const msg_convert::VersionLookup lookup = maps_.find_or_wait(episode, req.map_version(), wait);
  if (lookup.waited)
    spdlog::info("request for map v{} of episode '{}' came before its map: {} after {:.2f} s", req.map_version(), episode,
                 lookup.found ? "the map arrived" : "no map", lookup.waited_s);
  if (!lookup.found) return Failure::not_found(lookup.reason(episode, req.map_version(), config_.wait_s, config_.maps_per_episode));
  const msg_convert::MapVersion& version = *lookup.found;
  GraspRequest r;
  r.num_grasps = static_cast<int>(std::min<std::uint32_t>(req.num_grasps(), 1u << 30));
  r.langevin_steps = static_cast<int>(std::min<std::uint32_t>(req.langevin_steps(), 1u << 30));
  r.fit_steps = static_cast<int>(std::min<std::uint32_t>(req.fit_steps(), 1u << 30));
  r.seed = req.seed();
  r.with_entropy_gradient = req.with_entropy_gradient();
  const Expected<GraspSampleResult> result = inference_.sample(msg_convert::to_splat_map(version.map), r);
  if (!result) return result.failure().within("map v" + std::to_string(req.map_version()) + ": ");

  msg::GraspSet rep;
  rep.episode_id(req.episode_id());
  rep.map_version(req.map_version());
  rep.mean_entropy(result->mean_entropy);
  rep.compute_s(result->compute_s);
  rep.grasp_model(inference_.model().training_set_hash.substr(0, 64));
  for (const ScoredGrasp& g : result->grasps) {
    msg::Grasp m;
    m.pose(msg_convert::to_msg(g.world_T_tcp));
    m.width_m(g.width_m);
    m.p_success(g.p_success);
    m.p_failure(g.p_failure);
    m.entropy(g.entropy);
    m.energy(g.energy);
    rep.grasps().push_back(m);
  }
  if (req.with_entropy_gradient()) {
    msg::EntropyGradient grad;
    grad.reply().client_id(req.request().client_id());
    grad.reply().request_id(req.request().request_id());
    grad.reply().stamp(dds::now_stamp());
    grad.reply().status(msg::STATUS_OK);
    grad.episode_id(req.episode_id());
    grad.map_version(req.map_version());
    grad.num_gaussians(static_cast<std::uint32_t>(result->gradient.num_gaussians));
    grad.mean_entropy(result->mean_entropy);
    grad.indices(result->gradient.indices);
    grad.grad_means(result->gradient.grad_means);
    gradient_writer_.write(grad);
  }
  spdlog::info("episode '{}' map v{}: {} grasps (T {}, T_fit {}), best p_S {:.3f}, eta {:.4f}{}, {:.2f} s", episode,
               req.map_version(), result->grasps.size(), r.langevin_steps, r.fit_steps,
               result->grasps.empty() ? 0.0 : result->grasps.front().p_success, result->mean_entropy,
               req.with_entropy_gradient() ? ", with the entropy gradient" : "", result->compute_s);
  return rep;
}

}  // namespace agdds::inference
