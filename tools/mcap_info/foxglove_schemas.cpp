#include "foxglove_schemas.hpp"

#include <initializer_list>
#include <stdexcept>
#include <utility>

namespace agdds::mcap_info::foxglove {
namespace {

using Json = nlohmann::ordered_json;
using Fields = std::initializer_list<std::pair<const char*, Json>>;

// An object with these properties, all required (we always write every field).
Json object(Fields fields, const char* title = nullptr) {
  Json o;
  if (title) o["title"] = title;
  o["type"] = "object";
  Json props = Json::object();
  Json required = Json::array();
  for (const auto& [name, schema] : fields) {
    props[name] = schema;
    required.push_back(name);
  }
  o["properties"] = std::move(props);
  o["required"] = std::move(required);
  return o;
}

Json integer(int minimum = 0) { return {{"type", "integer"}, {"minimum", minimum}}; }
Json number() { return {{"type", "number"}}; }
Json string() { return {{"type", "string"}}; }
Json boolean() { return {{"type", "boolean"}}; }
Json bytes() { return {{"type", "string"}, {"contentEncoding", "base64"}}; }
Json array_of(Json items) { return {{"type", "array"}, {"items", std::move(items)}}; }
Json numbers(int count) { return {{"type", "array"}, {"items", number()}, {"minItems", count}, {"maxItems", count}}; }
// An array we always write empty (a primitive kind the export does not use).
Json empty_array() { return {{"type", "array"}, {"maxItems", 0}}; }
Json enum_of(std::initializer_list<int> values) {
  Json e = Json::array();
  for (int v : values) e.push_back(v);
  return {{"type", "integer"}, {"enum", e}};
}

Json time() { return object({{"sec", integer()}, {"nsec", {{"type", "integer"}, {"minimum", 0}, {"maximum", 999999999}}}}); }
Json vector3() { return object({{"x", number()}, {"y", number()}, {"z", number()}}); }
Json quaternion() { return object({{"x", number()}, {"y", number()}, {"z", number()}, {"w", number()}}); }
Json pose() { return object({{"position", vector3()}, {"orientation", quaternion()}}); }
Json color() { return object({{"r", number()}, {"g", number()}, {"b", number()}, {"a", number()}}); }

}  // namespace

nlohmann::ordered_json schema(const std::string& name) {
  if (name == kRawImage)
    return object({{"timestamp", time()},
                   {"frame_id", string()},
                   {"width", integer()},
                   {"height", integer()},
                   {"encoding", string()},
                   {"step", integer()},
                   {"data", bytes()}},
                  kRawImage);
  if (name == kCameraCalibration)
    return object({{"timestamp", time()},
                   {"frame_id", string()},
                   {"width", integer()},
                   {"height", integer()},
                   {"distortion_model", string()},
                   {"D", array_of(number())},
                   {"K", numbers(9)},
                   {"R", numbers(9)},
                   {"P", numbers(12)}},
                  kCameraCalibration);
  if (name == kFrameTransform)
    return object({{"timestamp", time()},
                   {"parent_frame_id", string()},
                   {"child_frame_id", string()},
                   {"translation", vector3()},
                   {"rotation", quaternion()}},
                  kFrameTransform);
  if (name == kPointCloud)
    return object({{"timestamp", time()},
                   {"frame_id", string()},
                   {"pose", pose()},
                   {"point_stride", integer()},
                   // type: 1 UINT8, 2 INT8, 3 UINT16, 4 INT16, 5 UINT32, 6 INT32, 7 FLOAT32, 8 FLOAT64
                   {"fields", array_of(object({{"name", string()}, {"offset", integer()}, {"type", enum_of({1, 2, 3, 4, 5, 6, 7, 8})}}))},
                   {"data", bytes()}},
                  kPointCloud);
  if (name == kSceneUpdate) {
    const Json arrow = object({{"pose", pose()},
                               {"shaft_length", number()},
                               {"shaft_diameter", number()},
                               {"head_length", number()},
                               {"head_diameter", number()},
                               {"color", color()}});
    const Json entity = object({{"timestamp", time()},
                                {"frame_id", string()},
                                {"id", string()},
                                {"lifetime", time()},
                                {"frame_locked", boolean()},
                                {"metadata", array_of(object({{"key", string()}, {"value", string()}}))},
                                {"arrows", array_of(arrow)},
                                {"cubes", empty_array()},
                                {"spheres", empty_array()},
                                {"cylinders", empty_array()},
                                {"lines", empty_array()},
                                {"triangles", empty_array()},
                                {"texts", empty_array()},
                                {"models", empty_array()}});
    // deletion type: 0 MATCHING_ID, 1 ALL
    const Json deletion = object({{"timestamp", time()}, {"type", enum_of({0, 1})}, {"id", string()}});
    return object({{"deletions", array_of(deletion)}, {"entities", array_of(entity)}}, kSceneUpdate);
  }
  throw std::invalid_argument("no Foxglove schema of ours is named '" + name + "'");
}

}  // namespace agdds::mcap_info::foxglove
