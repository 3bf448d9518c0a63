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

/// Highest domain id whose ports stay below 65536 with our port mapping (7400 + 250 * id + ...).
inline constexpr int kMaxDomainId = 232;

/// Options common to every binary (see add_dds_cli_options in cli.hpp).
struct DdsOptions {
  std::optional<int> domain_id;  ///< unset: AGDDS_DOMAIN_ID, else 0
  std::string profile_file;      ///< empty: AGDDS_DDS_PROFILE, else the compiled-in loopback profile
  std::string log_level = "info";
};

/// Domain id from the flag, else the environment, else 0. Throws std::invalid_argument with the
/// reason when the value is not an integer in [0, kMaxDomainId].
int resolve_domain_id(const DdsOptions& options);

/// Loads the profile the options select (once per process and file) and returns a description
/// of its source for logs ("built-in loopback profile" or the file path). Throws
/// std::runtime_error when the file cannot be loaded or lacks the participant profile.
std::string load_profiles(const DdsOptions& options);

/// The XML text of the built-in loopback profile.
const char* builtin_loopback_profile_xml();

}  // namespace agdds::dds
