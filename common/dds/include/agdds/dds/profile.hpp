#pragma once
// Which XML profile and domain a participant uses. The rule: every participant of the project
// loads the loopback-only profile compiled from deploy/profiles/loopback.xml, unless the user
// names another file explicitly (flag --dds-profile or env AGDDS_DDS_PROFILE).

#include <optional>
#include <string>

namespace agdds::dds {

/// Name of the participant profile every profile file of ours defines.
inline constexpr const char* kParticipantProfile = "agdds_participant";

/// Environment variables read when the matching flag is not given.
inline constexpr const char* kDomainEnv = "AGDDS_DOMAIN_ID";
inline constexpr const char* kProfileEnv = "AGDDS_DDS_PROFILE";

/// Highest domain id whose ports all stay below 65536 with our profile: a participant's user
/// unicast port is 7400 + 250 * id + 11 + 2 * participant_id, and the loopback profile probes
/// participant ids 0..63 as initial peers (maxInitialPeersRange 64), so id 232 would need port
/// 65537 ("Calculated port number is too high"); 231 tops out at 65287.
inline constexpr int kMaxDomainId = 231;

/// Options common to every binary (see add_dds_cli_options in cli.hpp).
struct DdsOptions {
  std::optional<int> domain_id;  ///< unset: AGDDS_DOMAIN_ID, else 0
  std::string profile_file;      ///< empty: AGDDS_DDS_PROFILE, else the compiled-in loopback profile
  std::string log_level = "info";
};

/// Domain id from the flag, else the environment, else 0. Throws std::invalid_argument with the
/// reason when the value is not an integer in [0, kMaxDomainId].
int resolve_domain_id(const DdsOptions& options);

/// Loads the QoS classes (always, compiled in from deploy/profiles/qos.xml) and the participant
/// profile the options select (once per process and source). Returns a description of the
/// participant profile's source for logs. Throws std::runtime_error when the file cannot be
/// loaded or lacks the participant profile.
std::string load_profiles(const DdsOptions& options);

/// The XML text of the built-in participant profile (deploy/profiles/loopback.xml).
const char* builtin_loopback_profile_xml();
/// The XML text of the QoS classes (deploy/profiles/qos.xml).
const char* builtin_qos_profile_xml();

}  // namespace agdds::dds
