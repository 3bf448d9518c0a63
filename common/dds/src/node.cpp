#include "agdds/dds/node.hpp"

#include <unistd.h>

#include <atomic>
#include <memory>
#include <mutex>
#include <stdexcept>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/log/Log.hpp>
#include <spdlog/spdlog.h>

namespace agdds::dds {
namespace fdds = eprosima::fastdds::dds;

namespace {
std::string hostname() {
  char buf[256] = {0};
  if (gethostname(buf, sizeof(buf) - 1) != 0) return "unknown-host";
  return buf;
}

// Fast DDS's log entries go through spdlog (our format and levels, no ANSI colour codes in the
// user's terminal or the services' log files).
//
// One entry is expected and not a fault: each SHM transport, when it starts, allocates its whole
// segment once to touch the pages and frees it; the first real send then recovers that buffer
// through the "not being processed" path, which logs "Buffer is being invalidated, segment_size may
// be insufficient" whether or not anything was lost (SharedMemManager::Segment::recover_buffers,
// Fast DDS 2.9 and later). So each participant this process creates excuses one such entry (shown at
// debug); any further one is a real overflow and stays a warning.
//
// "Automatically unmatching on ~WriterProxy" and "Data received when NO readers are listening" are
// teardown, not faults either: a reader deleted while a writer of the same process is still matched
// to it (a service hears its own status topic), and a sample still in flight when the process has
// deleted its readers. Shown at debug.
std::atomic<int> expected_shm_start_entries{0};

class SpdlogConsumer : public fdds::LogConsumer {
 public:
  void Consume(const fdds::Log::Entry& e) override {
    const char* category = e.context.category ? e.context.category : "fastdds";
    if (e.message.find("Buffer is being invalidated") != std::string::npos &&
        expected_shm_start_entries.fetch_sub(1) > 0) {
      spdlog::debug("fastdds {}: {} (the SHM transport's start-up buffer, expected once per participant)", category,
                    e.message);
      return;
    }
    if (e.message.find("Buffer is being invalidated") != std::string::npos) expected_shm_start_entries.store(0);
    // A LAN profile whitelists loopback beside the LAN interface (deploy/lan): each send to a peer
    // on another host is also tried from the loopback socket, which the kernel refuses (EINVAL).
    if (category == std::string("RTPS_MSG_OUT") && e.message.rfind("Invalid argument", 0) == 0) {
      spdlog::debug("fastdds {}: {} (a loopback socket cannot send to another host)", category, e.message);
      return;
    }
    if (e.message.find("Automatically unmatching on ~WriterProxy") != std::string::npos) {
      spdlog::debug("fastdds {}: {} (a reader deleted before a writer of this process)", category, e.message);
      return;
    }
    // Samples in flight for a reader this process has just deleted (when stopping, or the duplicate
    // check's short-lived status reader at start-up) arrive for no reader.
    if (e.message.find("Data received when NO readers are listening") != std::string::npos ||
        e.message.find("No Reader accepts this message") != std::string::npos) {
      spdlog::debug("fastdds {}: {} (a sample for a reader already deleted)", category, e.message);
      return;
    }
    // DDS Security: a message from a peer whose crypto keys have not arrived yet (the key exchange
    // of a new match is still under way). Reliable samples are sent again once the keys are there;
    // hundreds of these per start-up say nothing the user can act on.
    if (category == std::string("SECURITY_CRYPTO") && e.message.find("No key material yet") != std::string::npos) {
      spdlog::debug("fastdds {}: {} (the key exchange of a new match is under way)", category, e.message);
      return;
    }
    // A participant that stops unlocks its SHM lock file, then removes it; in between, another
    // participant starting on this host may take the unlocked file for a dead process's and remove
    // it first (Fast DDS's zombie clean-up). The file is gone either way (RobustExclusiveLock,
    // Fast DDS 2.9); seen when contract tests start and stop services side by side.
    if (category == std::string("RTPS_TRANSPORT_SHM") && e.message.rfind("Failed to remove ", 0) == 0 &&
        e.message.size() > 3 && e.message.compare(e.message.size() - 3, 3, "_el") == 0) {
      spdlog::debug("fastdds {}: {} (removed already by another participant's clean-up)", category, e.message);
      return;
    }
    switch (e.kind) {
      case fdds::Log::Kind::Error:
        spdlog::error("fastdds {}: {}", category, e.message);
        break;
      case fdds::Log::Kind::Warning:
        spdlog::warn("fastdds {}: {}", category, e.message);
        break;
      default:
        spdlog::info("fastdds {}: {}", category, e.message);
    }
  }
};

void route_fastdds_log_to_spdlog() {
  static std::once_flag once;
  std::call_once(once, [] {
    // spdlog's registry first, so that it outlives Fast DDS's log thread at exit (function statics
    // are destroyed in reverse order of construction).
    spdlog::default_logger();
    fdds::Log::ClearConsumers();
    fdds::Log::RegisterConsumer(std::make_unique<SpdlogConsumer>());
    // Warnings help when a profile is misread.
    fdds::Log::SetVerbosity(fdds::Log::Warning);
  });
}

template <class T>
TopicInfo info(const TopicSpec<T>& spec) {
  typename PubSubTypeOf<T>::type type;
  return {spec.name, type.getName(), spec.qos};
}
}  // namespace

Node::Node(const std::string& name, const DdsOptions& options) : name_(name) {
  static std::atomic<int> counter{0};
  route_fastdds_log_to_spdlog();
  ++expected_shm_start_entries;
  domain_id_ = resolve_domain_id(options);
  profile_source_ = load_profiles(options);
  client_id_ = name + "@" + hostname() + ":" + std::to_string(getpid()) + "#" + std::to_string(counter++);
  if (client_id_.size() > 64) client_id_ = client_id_.substr(client_id_.size() - 64);

  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos qos;
  factory->get_participant_qos_from_profile(kParticipantProfile, qos);
  qos.name(name);
  for (const auto& p : qos.properties().properties())
    if (p.name() == "dds.sec.auth.plugin") secured_ = true;
  participant_ = factory->create_participant(static_cast<fdds::DomainId_t>(domain_id_), qos);
  if (!participant_)
    throw std::runtime_error("cannot create DDS participant '" + name + "' on domain " + std::to_string(domain_id_) +
                             (secured_ ? " (DDS Security is on: check the certificate, key, governance and permissions "
                                         "files the profile names, and the Fast DDS error above)"
                                       : ""));
  publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (!publisher_ || !subscriber_) throw std::runtime_error("cannot create publisher/subscriber for '" + name + "'");
  spdlog::debug("dds: participant '{}' on domain {} with {}", name, domain_id_, profile_source_);
}

Node::~Node() {
  if (participant_) {
    // Entities first, then the participant: this is what releases the SHM segments and ports.
    participant_->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
}

fdds::Topic* Node::topic_by_type(const std::string& name, const std::function<fdds::TypeSupport()>& make_type) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (auto it = topics_.find(name); it != topics_.end()) return it->second;
  fdds::TypeSupport type = make_type();
  const std::string type_name = type.get_type_name();
  if (!participant_->find_type(type_name).get()) type.register_type(participant_);
  fdds::Topic* t = participant_->create_topic(name, type_name, fdds::TOPIC_QOS_DEFAULT);
  if (!t) throw std::runtime_error("cannot create topic '" + name + "' of type " + type_name);
  topics_[name] = t;
  return t;
}

namespace topics {
std::vector<TopicInfo> all() {
  return {info(service_status()),         info(service_command_request()), info(service_command_reply()),
          info(scene_reset_request()),    info(scene_reset_reply()),       info(camera_move_request()),
          info(camera_move_reply()),      info(rgbd_frames()),             info(grasp_execute_request()),
          info(grasp_execute_reply()),    info(gaussian_map()),            info(fisher_diagonal()),
          info(mapping_progress()),       info(frame_status()),            info(grasp_sample_request()),
          info(grasp_sample_reply()),     info(entropy_gradient()),        info(view_select_request()),
          info(view_select_reply()),      info(episode_scene()),           info(episode_command()),         info(episode_progress()),
          info(episode_result()),         info(bench_ping()),              info(bench_echo())};
}
}  // namespace topics

}  // namespace agdds::dds
