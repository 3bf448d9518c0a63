#include "opaque_type.hpp"

#include <cstring>

namespace agdds::recorder {

OpaqueType::OpaqueType(const std::string& type_name, uint32_t initial_size) {
  setName(type_name.c_str());
  m_typeSize = initial_size;
  m_isGetKeyDefined = false;  // the project's topics are unkeyed
  auto_fill_type_object(false);
  auto_fill_type_information(false);
}

bool OpaqueType::serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) {
  const auto* s = static_cast<SerializedSample*>(data);
  if (s->bytes.size() < 4 || s->bytes.size() > payload->max_size) return false;
  std::memcpy(payload->data, s->bytes.data(), s->bytes.size());
  payload->length = static_cast<uint32_t>(s->bytes.size());
  payload->encapsulation = static_cast<uint16_t>(s->bytes[0] << 8 | s->bytes[1]);  // big-endian representation id
  return true;
}

bool OpaqueType::deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) {
  auto* s = static_cast<SerializedSample*>(data);
  s->bytes.assign(payload->data, payload->data + payload->length);
  return true;
}

std::function<uint32_t()> OpaqueType::getSerializedSizeProvider(void* data) {
  const auto* s = static_cast<SerializedSample*>(data);
  return [s] { return static_cast<uint32_t>(s->bytes.size()); };
}

void* OpaqueType::createData() { return new SerializedSample(); }

void OpaqueType::deleteData(void* data) { delete static_cast<SerializedSample*>(data); }

bool OpaqueType::getKey(void*, eprosima::fastrtps::rtps::InstanceHandle_t*, bool) { return false; }

}  // namespace agdds::recorder
