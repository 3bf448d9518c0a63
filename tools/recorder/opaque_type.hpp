#pragma once
// A TopicDataType that knows only a type name and carries samples as their serialized bytes
// (RTPS encapsulation included). Fast DDS 2.9 matches endpoints by type name when no TypeObject is
// present, so a reader of this type receives any writer's samples of that name unchanged, without
// the recorder being compiled against the type.

#include <cstdint>
#include <string>
#include <vector>

#include <fastdds/dds/topic/TopicDataType.hpp>

namespace agdds::recorder {

/// One sample: exactly the bytes of the serialized payload.
struct SerializedSample {
  std::vector<uint8_t> bytes;
};

class OpaqueType : public eprosima::fastdds::dds::TopicDataType {
 public:
  /// `type_name` as the writers register it ("agdds::msg::BenchSample"). `initial_size` is the
  /// payload size preallocated per sample; readers must use a reallocating memory policy.
  explicit OpaqueType(const std::string& type_name, uint32_t initial_size = 4096);

  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override;
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override;
  std::function<uint32_t()> getSerializedSizeProvider(void* data) override;
  void* createData() override;
  void deleteData(void* data) override;
  bool getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* handle, bool force_md5) override;
};

}  // namespace agdds::recorder
