#pragma once
// A Node is the one DomainParticipant of a process, created from our XML profile, with one
// publisher and one subscriber and the topics its readers and writers use.

#include <atomic>
#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "agdds/dds/profile.hpp"
#include "agdds/dds/topics.hpp"

namespace agdds::dds {

/// A writer reports a new match before the other side has matched it back (discovery is not
/// symmetric in time), and a volatile sample written in that gap can be lost there. Seen: under
/// DDS Security, where the other side also needs the keys, an orchestrator's scene reset never
/// reached arm_sim; without it, a first camera move went by data-sharing, which never repairs the
/// gap (data-sharing is off for requests now: deploy/profiles/qos.xml). A writer
/// whose first sample matters (a request, a command, a replay) waits until its match is
/// Node::match_settle() old.
inline constexpr std::chrono::milliseconds kMatchSettle{500};
inline constexpr std::chrono::milliseconds kSecureMatchSettle{1500};

class Node {
 public:
  /// Creates the participant `name` (the service or tool name) on the domain and profile the
  /// options select (see profile.hpp). Throws std::runtime_error with the reason on failure.
  Node(const std::string& name, const DdsOptions& options = {});
  ~Node();
  Node(const Node&) = delete;
  Node& operator=(const Node&) = delete;

  const std::string& name() const { return name_; }
  int domain_id() const { return domain_id_; }
  /// Unique per process and node: "<name>@<hostname>:<pid>#<n>". Used as client_id in requests.
  const std::string& client_id() const { return client_id_; }
  /// Request ids are drawn per node, not per client: replies are kept (TRANSIENT_LOCAL), so a
  /// client made later on the same node (the same client_id) must never reuse an id whose reply
  /// an earlier client left in a server's history.
  uint64_t take_request_id() { return next_request_id_++; }
  uint64_t next_request_id() const { return next_request_id_; }
  /// Where the profile came from (for the start-up log line).
  const std::string& profile_source() const { return profile_source_; }
  /// True when the profile turns DDS Security on (deploy/security/make-security.sh).
  bool secured() const { return secured_; }
  /// How old a new match must be before a first sample that matters is written (kMatchSettle).
  std::chrono::milliseconds match_settle() const { return secured_ ? kSecureMatchSettle : kMatchSettle; }
  /// Said after "cannot create writer/reader for T": under DDS Security the usual reason is the
  /// identity's grants; "" otherwise.
  std::string refusal_hint(const char* action) const {
    return secured_ ? std::string(" (DDS Security is on: do the permissions of this identity grant ") + action +
                          " it? see docs/deploy.md)"
                    : std::string();
  }

  eprosima::fastdds::dds::DomainParticipant* participant() { return participant_; }
  eprosima::fastdds::dds::Publisher* publisher() { return publisher_; }
  eprosima::fastdds::dds::Subscriber* subscriber() { return subscriber_; }

  /// The topic of a catalogue entry, created (and its type registered) on first use.
  template <class T>
  eprosima::fastdds::dds::Topic* topic(const TopicSpec<T>& spec) {
    return topic_by_type(spec.name, [] { return eprosima::fastdds::dds::TypeSupport(new typename PubSubTypeOf<T>::type()); });
  }

  /// A topic for a type support built elsewhere (type-agnostic tools).
  eprosima::fastdds::dds::Topic* topic_by_type(const std::string& name,
                                              const std::function<eprosima::fastdds::dds::TypeSupport()>& make_type);

 private:
  std::string name_;
  int domain_id_ = 0;
  std::string client_id_;
  std::atomic<uint64_t> next_request_id_{1};
  std::string profile_source_;
  bool secured_ = false;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::mutex mutex_;
  std::map<std::string, eprosima::fastdds::dds::Topic*> topics_;
};

}  // namespace agdds::dds
