#pragma once
// What the inspector's exports share about recorded messages: a channel's type name and the
// deserialization of its recorded bytes with the generated types.

#include <cstdint>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

#include <fastdds/rtps/common/SerializedPayload.h>

#include "agdds/mcap/reader.hpp"

namespace agdds::mcap_info {

/// The channel's `type_name` metadata (the recorder writes it), else its schema's name.
inline std::string recorded_type(const mcap::Reader& r, const mcap::Channel& ch) {
  if (auto it = ch.metadata.find("type_name"); it != ch.metadata.end() && !it->second.empty()) return it->second;
  auto s = r.schemas().find(ch.schema_id);
  return s != r.schemas().end() ? s->second.name : "";
}

/// The recorded bytes are the serialized payload with its encapsulation header, as on the wire.
/// False when they are not the CDR of a T.
template <class PubSubType, class T>
bool deserialize_recorded(const std::vector<uint8_t>& bytes, T& out) {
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

}  // namespace agdds::mcap_info
