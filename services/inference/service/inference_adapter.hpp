#pragma once
// DDS adapter of the inference service. In: the mapping service's GaussianMaps (kept per episode
// by version) and GraspSampleRequests. Out: a GraspSet per request (sorted by p_S, compute time),
// and, when asked, the EntropyGradient d eta / d means keyed to that map version.
// Threads (dds/service_runtime.hpp): maps arrive on a DDS listener thread and go into the store;
// requests run one at a time on the kit's request thread (one arriving meanwhile gets BUSY); a
// request whose map has not arrived yet waits for it up to wait_s, then is refused.

#include <string>

#include "agdds/dds/io.hpp"
#include "agdds/dds/service_runtime.hpp"
#include "agdds/inference/grasp_inference.hpp"
#include "agdds/msg_convert/map_versions.hpp"

namespace agdds::inference {

struct InferenceServiceConfig {
  std::string model_path;   ///< weights file (grasp_model_file.hpp)
  int threads = 2;          ///< sampling threads (results do not depend on it)
  MapPointSettings points;  ///< what the model sees of a map
  std::size_t maps_per_episode = 8;  ///< versions kept per episode; older ones are "stale"
  /// How long a request waits for a map version newer than any held: DDS does not order the map
  /// topic against the request topic, so a request may overtake the map it names (seen beside two
  /// benchmark runs; more likely across hosts). Keep it well below the clients' call timeout (the
  /// service is BUSY meanwhile), so that a map that never comes is refused, not timed out.
  double wait_s = 2.0;
};

class InferenceAdapter {
 public:
  /// Throws std::runtime_error when the weights file does not load (the reason names the mismatch).
  InferenceAdapter(dds::ServiceRuntime& runtime, const InferenceServiceConfig& config);

 private:
  Expected<msg::GraspSet> on_sample(const msg::GraspSampleRequest& req);
  nlohmann::json describe() const;

  const InferenceServiceConfig config_;
  GraspInference inference_;
  msg_convert::MapVersionStore maps_;
  dds::Writer<msg::EntropyGradient> gradient_writer_;
};

}  // namespace agdds::inference
