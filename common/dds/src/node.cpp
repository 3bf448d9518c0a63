#include "agdds/dds/node.hpp"

#include <unistd.h>

#include <atomic>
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

template <class T>
TopicInfo info(const TopicSpec<T>& spec) {
  typename PubSubTypeOf<T>::type type;
  return {spec.name, type.getName(), spec.qos};
}
}  // namespace

Node::Node(const std::string& name, const DdsOptions& options) : name_(name) {
  static std::atomic<int> counter{0};
  // Fast DDS logs to stdout by default at Error; warnings help when a profile is misread.
  fdds::Log::SetVerbosity(fdds::Log::Warning);
  domain_id_ = resolve_domain_id(options);
  profile_source_ = load_profiles(options);
  client_id_ = name + "@" + hostname() + ":" + std::to_string(getpid()) + "#" + std::to_string(counter++);
  if (client_id_.size() > 64) client_id_ = client_id_.substr(client_id_.size() - 64);

  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos qos;
  factory->get_participant_qos_from_profile(kParticipantProfile, qos);
  qos.name(name);
  participant_ = factory->create_participant(static_cast<fdds::DomainId_t>(domain_id_), qos);
  if (!participant_) throw std::runtime_error("cannot create DDS participant '" + name + "' on domain " + std::to_string(domain_id_));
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
