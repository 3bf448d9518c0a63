#pragma once
// JSON Schemas of the Foxglove well-known message types that the Foxglove export writes
// (foxglove.RawImage, CameraCalibration, FrameTransform, PointCloud, SceneUpdate), written from
// Foxglove's published message reference (https://docs.foxglove.dev/docs/visualization/message-schemas).
// They describe the fields we fill, with the published field names and types; byte fields carry
// "contentEncoding": "base64", which tells a JSON reader (Foxglove's included) to decode them.
// tests/node checks them against the published schemas of the @foxglove/schemas package.

#include <string>

#include <nlohmann/json.hpp>

namespace agdds::mcap_info::foxglove {

inline constexpr const char* kRawImage = "foxglove.RawImage";
inline constexpr const char* kCameraCalibration = "foxglove.CameraCalibration";
inline constexpr const char* kFrameTransform = "foxglove.FrameTransform";
inline constexpr const char* kPointCloud = "foxglove.PointCloud";
inline constexpr const char* kSceneUpdate = "foxglove.SceneUpdate";

/// The schema of one of the names above (its "title" is the name). Throws std::invalid_argument
/// for another name.
nlohmann::ordered_json schema(const std::string& name);

}  // namespace agdds::mcap_info::foxglove
