#pragma once
// A message as the CDR bytes a writer sends (serialized payload with its encapsulation header, as
// on the wire and in a recording), and back, with the fastddsgen-generated PubSubTypes.

#include <cstdint>
#include <cstring>
#include <exception>
#include <vector>

#include <fastdds/rtps/common/SerializedPayload.h>

namespace agdds::dds {

/// The CDR bytes of `message`; empty when the type cannot serialize it.
template <class PubSubType, class T>
std::vector<uint8_t> to_cdr(const T& message) {
  PubSubType type;
  T& m = const_cast<T&>(message);  // the generated API takes non-const pointers; neither call writes
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&m)());
  if (!type.serialize(&m, &payload)) return {};
  return std::vector<uint8_t>(payload.data, payload.data + payload.length);
}

/// Reads `bytes` as the CDR of a T into `out`; false when they are not (truncated, another type).
template <class PubSubType, class T>
bool from_cdr(const std::vector<uint8_t>& bytes, T& out) {
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<uint32_t>(bytes.size()));
  std::memcpy(payload.data, bytes.data(), bytes.size());
  payload.length = static_cast<uint32_t>(bytes.size());
  PubSubType type;
  try {
    return type.deserialize(&payload, &out);
  } catch (const std::exception&) {
    return false;
  }
}

}  // namespace agdds::dds
