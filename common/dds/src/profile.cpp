#include "agdds/dds/profile.hpp"

#include <cstdlib>
#include <cstring>
#include <mutex>
#include <set>
#include <stdexcept>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

namespace agdds::dds {
namespace detail {
extern const char* const kLoopbackProfileXml;
extern const char* const kQosProfileXml;
}

namespace fdds = eprosima::fastdds::dds;

const char* builtin_loopback_profile_xml() { return detail::kLoopbackProfileXml; }
const char* builtin_qos_profile_xml() { return detail::kQosProfileXml; }

int resolve_domain_id(const DdsOptions& options) {
  int id = 0;
  if (options.domain_id) {
    id = *options.domain_id;
  } else if (const char* env = std::getenv(kDomainEnv); env && *env) {
    char* end = nullptr;
    const long v = std::strtol(env, &end, 10);
    if (*end != '\0') throw std::invalid_argument(std::string(kDomainEnv) + "='" + env + "' is not an integer");
    id = static_cast<int>(v);
  }
  if (id < 0 || id > kMaxDomainId)
    throw std::invalid_argument("domain id " + std::to_string(id) + " is outside 0.." + std::to_string(kMaxDomainId));
  return id;
}

std::string load_profiles(const DdsOptions& options) {
  static std::mutex mutex;
  static std::set<std::string> loaded;  // Fast DDS rejects loading the same profile names twice
  std::string file = options.profile_file;
  if (file.empty())
    if (const char* env = std::getenv(kProfileEnv); env && *env) file = env;

  std::lock_guard<std::mutex> lock(mutex);
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  if (!loaded.count("<qos>")) {
    const char* xml = builtin_qos_profile_xml();
    if (factory->load_XML_profiles_string(xml, std::strlen(xml)) != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK)
      throw std::runtime_error("cannot load the built-in QoS profiles (deploy/profiles/qos.xml)");
    loaded.insert("<qos>");
  }
  const std::string key = file.empty() ? std::string("<builtin>") : file;
  if (!loaded.count(key)) {
    eprosima::fastrtps::types::ReturnCode_t rc;
    if (file.empty()) {
      const char* xml = builtin_loopback_profile_xml();
      rc = factory->load_XML_profiles_string(xml, std::strlen(xml));
    } else {
      rc = factory->load_XML_profiles_file(file);
    }
    if (rc != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK)
      throw std::runtime_error("cannot load DDS profile " + (file.empty() ? std::string("(built-in)") : file));
    loaded.insert(key);
  }
  fdds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(kParticipantProfile, qos) != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK)
    throw std::runtime_error("DDS profile " + key + " has no participant profile '" + kParticipantProfile + "'");
  return file.empty() ? std::string("built-in loopback profile (deploy/profiles/loopback.xml)") : file;
}

}  // namespace agdds::dds
