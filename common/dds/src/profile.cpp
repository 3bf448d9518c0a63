#include "agdds/dds/profile.hpp"

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <mutex>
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
  static bool qos_loaded = false;
  static std::string active;  // the participant profile source of this process, once chosen
  std::string file = options.profile_file;
  if (file.empty())
    if (const char* env = std::getenv(kProfileEnv); env && *env) file = env;
  const std::string key = file.empty() ? std::string("<built-in>") : file;

  // A user file must define our participant profile itself: falling back to anything else would
  // hide a typo behind different network behaviour.
  std::string file_text;
  if (!file.empty()) {
    std::ifstream in(file);
    if (!in) throw std::runtime_error("cannot read DDS profile file " + file);
    std::stringstream ss;
    ss << in.rdbuf();
    file_text = ss.str();
    if (file_text.find(std::string("profile_name=\"") + kParticipantProfile + "\"") == std::string::npos)
      throw std::runtime_error("DDS profile file " + file + " defines no participant profile '" +
                               kParticipantProfile + "'");
  }

  std::lock_guard<std::mutex> lock(mutex);
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  using RC = eprosima::fastrtps::types::ReturnCode_t;
  if (!qos_loaded) {
    const char* xml = builtin_qos_profile_xml();
    if (factory->load_XML_profiles_string(xml, std::strlen(xml)) != RC::RETCODE_OK)
      throw std::runtime_error("cannot load the built-in QoS profiles (deploy/profiles/qos.xml)");
    qos_loaded = true;
  }
  if (!active.empty() && active != key)
    throw std::runtime_error("this process already uses DDS participant profile " + active + "; cannot also use " + key);
  if (active.empty()) {
    RC rc = file.empty() ? factory->load_XML_profiles_string(builtin_loopback_profile_xml(),
                                                             std::strlen(builtin_loopback_profile_xml()))
                         : factory->load_XML_profiles_string(file_text.c_str(), file_text.size());
    if (rc != RC::RETCODE_OK) throw std::runtime_error("Fast DDS rejected the DDS profile " + key);
    fdds::DomainParticipantQos qos;
    if (factory->get_participant_qos_from_profile(kParticipantProfile, qos) != RC::RETCODE_OK)
      throw std::runtime_error("DDS profile " + key + " has no participant profile '" + kParticipantProfile + "'");
    active = key;
  }
  return file.empty() ? std::string("built-in loopback profile (deploy/profiles/loopback.xml)") : file;
}

}  // namespace agdds::dds
