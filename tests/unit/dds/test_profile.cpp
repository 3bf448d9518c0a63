// The built-in profile is what keeps every participant on loopback: check what Fast DDS actually
// parsed from it, not the XML text.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>

#include "agdds/dds/node.hpp"
#include "agdds/dds/profile.hpp"

namespace agdds::dds {
namespace {
namespace fdds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastdds::rtps;

TEST(DomainId, FlagWinsOverEnvironmentAndBothAreRangeChecked) {
  DdsOptions o;
  o.domain_id = 17;
  EXPECT_EQ(resolve_domain_id(o), 17);
  o.domain_id = 233;
  EXPECT_THROW(resolve_domain_id(o), std::invalid_argument);
  o.domain_id = -1;
  EXPECT_THROW(resolve_domain_id(o), std::invalid_argument);

  const char* saved = std::getenv(kDomainEnv);
  const std::string keep = saved ? saved : "";
  DdsOptions e;
  setenv(kDomainEnv, "42", 1);
  EXPECT_EQ(resolve_domain_id(e), 42);
  setenv(kDomainEnv, "4x", 1);
  EXPECT_THROW(resolve_domain_id(e), std::invalid_argument);
  unsetenv(kDomainEnv);
  EXPECT_EQ(resolve_domain_id(e), 0);
  if (saved) setenv(kDomainEnv, keep.c_str(), 1);
}

TEST(BuiltinProfile, ParsesToLoopbackOnlyTransportsWithoutMulticast) {
  DdsOptions o;
  const std::string source = load_profiles(o);
  EXPECT_NE(source.find("loopback"), std::string::npos);
  fdds::DomainParticipantQos qos;
  ASSERT_EQ(fdds::DomainParticipantFactory::get_instance()->get_participant_qos_from_profile(kParticipantProfile, qos),
            eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK);

  EXPECT_FALSE(qos.transport().use_builtin_transports) << "built-in transports multicast on every interface";
  ASSERT_EQ(qos.transport().user_transports.size(), 2u);
  bool has_shm = false, has_udp = false;
  for (const auto& t : qos.transport().user_transports) {
    if (auto* shm = dynamic_cast<rtps::SharedMemTransportDescriptor*>(t.get())) {
      has_shm = true;
      EXPECT_GE(shm->segment_size(), 32u * 1024 * 1024) << "512 KiB default drops RGB-D frames";
    } else if (auto* udp = dynamic_cast<rtps::UDPv4TransportDescriptor*>(t.get())) {
      has_udp = true;
      EXPECT_EQ(udp->interfaceWhiteList, std::vector<std::string>{"127.0.0.1"});
      EXPECT_GT(udp->maxInitialPeersRange, 4u) << "more than 4 participants share a host and domain";
    } else {
      ADD_FAILURE() << "unexpected transport in the profile";
    }
  }
  EXPECT_TRUE(has_shm);
  EXPECT_TRUE(has_udp);

  const auto& builtin = qos.wire_protocol().builtin;
  EXPECT_TRUE(builtin.metatrafficMulticastLocatorList.empty()) << "discovery must not use multicast";
  ASSERT_FALSE(builtin.metatrafficUnicastLocatorList.empty());
  for (const auto& loc : builtin.metatrafficUnicastLocatorList)
    EXPECT_EQ(eprosima::fastrtps::rtps::IPLocator::toIPv4string(loc), "127.0.0.1");
  ASSERT_FALSE(builtin.initialPeersList.empty());
  for (const auto& loc : builtin.initialPeersList)
    EXPECT_EQ(eprosima::fastrtps::rtps::IPLocator::toIPv4string(loc), "127.0.0.1");
}

// Fast DDS delivers every bounded type by data-sharing on one host unless told otherwise, and a
// data-sharing reader that matches late loses what was written before (docs/architecture.md):
// a camera-move request (bounded) was lost so in CI. Events and `large` keep it (a late writer-side
// match loses volatile samples on the transports instead); what Fast DDS parsed.
TEST(BuiltinProfile, DataSharingIsOffInTheRequestReplyStateAndStatusClasses) {
  Node node("profile_test");
  for (const std::string cls : {"request", "reply", "event", "state", "status", "large"}) {
    fdds::DataWriterQos w;
    fdds::DataReaderQos r;
    ASSERT_EQ(node.publisher()->get_datawriter_qos_from_profile(cls + ".writer", w), eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) << cls;
    ASSERT_EQ(node.subscriber()->get_datareader_qos_from_profile(cls + ".reader", r), eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) << cls;
    const auto expected = cls == "large" || cls == "event" ? fdds::DataSharingKind::AUTO : fdds::DataSharingKind::OFF;
    EXPECT_EQ(w.data_sharing().kind(), expected) << cls << ".writer";
    EXPECT_EQ(r.data_sharing().kind(), expected) << cls << ".reader";
  }
}

TEST(BuiltinProfile, CompiledInCopiesMatchTheFilesInDeploy) {
  auto read = [](const std::string& path) {
    FILE* f = std::fopen(path.c_str(), "rb");
    EXPECT_NE(f, nullptr) << path;
    std::string s;
    if (!f) return s;
    char buf[4096];
    size_t n;
    while ((n = std::fread(buf, 1, sizeof(buf), f)) > 0) s.append(buf, n);
    std::fclose(f);
    return s;
  };
  EXPECT_EQ(read(std::string(AGDDS_DEPLOY_DIR) + "/profiles/loopback.xml"), builtin_loopback_profile_xml());
  EXPECT_EQ(read(std::string(AGDDS_DEPLOY_DIR) + "/profiles/qos.xml"), builtin_qos_profile_xml());
}

TEST(ProfileFile, MissingFileAndMissingParticipantProfileAreReported) {
  DdsOptions o;
  o.profile_file = "/nonexistent/profile.xml";
  try {
    load_profiles(o);
    ADD_FAILURE() << "a missing profile file must be an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/profile.xml"), std::string::npos) << e.what();
  }
  const std::string path = ::testing::TempDir() + "/no_participant.xml";
  FILE* f = std::fopen(path.c_str(), "w");
  std::fputs("<?xml version=\"1.0\"?><dds xmlns=\"http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles\">"
             "<profiles><participant profile_name=\"someone_else\"><rtps/></participant></profiles></dds>", f);
  std::fclose(f);
  o.profile_file = path;
  try {
    load_profiles(o);
    ADD_FAILURE() << "a file without our participant profile must be an error, not a silent fallback";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("agdds_participant"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace agdds::dds
