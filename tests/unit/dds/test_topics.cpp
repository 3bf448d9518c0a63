// The topic catalogue is the one place topics are bound to types and QoS: every topic named in
// idl/topics.idl is in it, names are unique, and every QoS class it uses has both profiles.
#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include "agdds/dds/node.hpp"
#include "agdds/dds/profile.hpp"
#include "agdds/dds/topics.hpp"

namespace agdds::dds {
namespace {
namespace fdds = eprosima::fastdds::dds;

TEST(TopicCatalogue, CoversEveryTopicOfTheIdlExactlyOnce) {
  std::ifstream in(std::string(AGDDS_IDL_DIR) + "/topics.idl");
  ASSERT_TRUE(in);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string idl = ss.str();
  std::set<std::string> idl_names;
  const std::regex re(R"re(const string TOPIC_\w+ = "([^"]+)")re");
  for (auto it = std::sregex_iterator(idl.begin(), idl.end(), re); it != std::sregex_iterator(); ++it)
    idl_names.insert((*it)[1]);
  ASSERT_GE(idl_names.size(), 20u);

  std::set<std::string> catalogue;
  for (const auto& t : topics::all()) {
    EXPECT_TRUE(catalogue.insert(t.name).second) << "duplicate topic " << t.name;
    EXPECT_EQ(t.type_name.rfind("agdds::msg::", 0), 0u) << t.name << " has type " << t.type_name;
  }
  EXPECT_EQ(catalogue, idl_names);
}

TEST(TopicCatalogue, EveryQosClassHasWriterAndReaderProfilesThatAreCompatible) {
  Node node("test_topics");
  using RC = eprosima::fastrtps::types::ReturnCode_t;
  for (const auto& t : topics::all()) {
    fdds::DataWriterQos wq;
    fdds::DataReaderQos rq;
    ASSERT_EQ(node.publisher()->get_datawriter_qos_from_profile(t.qos + ".writer", wq), RC::RETCODE_OK)
        << t.qos << ".writer (topic " << t.name << ")";
    ASSERT_EQ(node.subscriber()->get_datareader_qos_from_profile(t.qos + ".reader", rq), RC::RETCODE_OK)
        << t.qos << ".reader (topic " << t.name << ")";
    // Requested must not exceed offered, or the endpoints never match.
    EXPECT_LE(rq.reliability().kind == fdds::RELIABLE_RELIABILITY_QOS, wq.reliability().kind == fdds::RELIABLE_RELIABILITY_QOS) << t.name;
    EXPECT_LE(rq.durability().kind, wq.durability().kind) << t.name;
    // Bounded histories everywhere (Fast DDS's default of 5000 preallocated samples is not).
    EXPECT_LE(wq.resource_limits().max_samples, 64) << t.name;
    EXPECT_LE(rq.resource_limits().max_samples, 64) << t.name;
    if (t.name.find("/request") != std::string::npos)
      EXPECT_EQ(wq.durability().kind, fdds::VOLATILE_DURABILITY_QOS) << "stale requests must not replay: " << t.name;
  }
}

TEST(TopicCatalogue, EveryTopicIsDocumentedInTheArchitecture) {
  std::ifstream in(std::string(AGDDS_SOURCE_DIR) + "/docs/architecture.md");
  ASSERT_TRUE(in);
  std::stringstream ss;
  ss << in.rdbuf();
  for (const auto& t : topics::all())
    EXPECT_NE(ss.str().find("`" + t.name + "`"), std::string::npos) << t.name << " is missing from docs/architecture.md";
}

TEST(TopicCatalogue, LargeTopicsUseBoundedTypesSoDataSharingApplies) {
  msg::RgbdFramePubSubType frame;
  msg::BenchSamplePubSubType bench;
  EXPECT_TRUE(frame.is_bounded());
  EXPECT_TRUE(bench.is_bounded());
  // A 1024 x 1024 frame must fit: rgb + depth + mask + instance ids.
  EXPECT_GE(frame.m_typeSize, 1024u * 1024 * (3 + 4 + 1 + 2));
}

}  // namespace
}  // namespace agdds::dds
