#include "recording_export.hpp"

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>

#include <fastdds/rtps/common/SerializedPayload.h>

#include "agdds/image_io/image_io.hpp"
#include "agdds/mcap/reader.hpp"
#include "agdds/msg/cameraPubSubTypes.h"
#include "agdds/msg/mapPubSubTypes.h"
#include "agdds/msg_convert/map_convert.hpp"
#include "agdds/msg_convert/validate.hpp"
#include "agdds/splat/ply_io.hpp"
#include "topic_filter.hpp"

namespace agdds::mcap_info {
namespace {

namespace fs = std::filesystem;

// The recorded bytes are the serialized payload with its encapsulation header, as on the wire.
template <class PubSubType, class T>
bool deserialize(const std::vector<uint8_t>& bytes, T& out) {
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

std::string type_of(const mcap::Reader& r, const mcap::Channel& ch) {
  if (auto it = ch.metadata.find("type_name"); it != ch.metadata.end() && !it->second.empty()) return it->second;
  auto s = r.schemas().find(ch.schema_id);
  return s != r.schemas().end() ? s->second.name : "";
}

std::string numbered(const char* prefix, uint64_t k) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%s_%05llu", prefix, static_cast<unsigned long long>(k));
  return buf;
}

image_io::RgbImage mask_image(int width, int height, const std::vector<uint8_t>& mask) {
  image_io::RgbImage img{width, height, std::vector<uint8_t>(static_cast<size_t>(width) * height * 3, 0)};
  for (size_t i = 0; i < mask.size(); ++i)
    if (mask[i]) img.rgb[3 * i] = img.rgb[3 * i + 1] = img.rgb[3 * i + 2] = 255;
  return img;
}

}  // namespace

ExportResult export_recording(const std::vector<std::string>& files, const ExportOptions& options) {
  ExportResult result;
  std::map<std::string, uint64_t> index_of_topic;  // messages of each exported topic so far
  const fs::path out_dir(options.output_dir);
  for (const std::string& path : files) {
    const mcap::Reader reader(path);
    std::map<uint16_t, std::pair<std::string, std::string>> exported;  // channel id -> (topic, type)
    for (const auto& [id, ch] : reader.channels()) {
      const std::string type = type_of(reader, ch);
      if (ch.message_encoding != "cdr" || (type != kRgbdFrameType && type != kGaussianMapType)) continue;
      if (recorder::topic_selected(ch.topic, options.include, options.exclude)) exported[id] = {ch.topic, type};
    }
    msg::RgbdFrame frame;
    msg::GaussianMap map;
    reader.for_each_message([&](const mcap::Message& m) {
      auto it = exported.find(m.channel_id);
      if (it == exported.end()) return;
      const auto& [topic, type] = it->second;
      const uint64_t k = index_of_topic[topic]++;
      std::string dir_name = topic;
      for (char& c : dir_name)
        if (c == '/') c = '_';
      const fs::path dir = out_dir / dir_name;
      fs::create_directories(dir);
      const std::string where = topic + " message " + std::to_string(k) + " (" + path + ")";
      if (type == kRgbdFrameType) {
        if (!deserialize<msg::RgbdFramePubSubType>(m.data, frame)) {
          result.skipped.push_back(where + ": not the CDR of an RgbdFrame");
          return;
        }
        if (const std::string why = msg_convert::validate_rgbd_frame(frame); !why.empty()) {
          result.skipped.push_back(where + ": " + why);
          return;
        }
        const int w = static_cast<int>(frame.intrinsics().width()), h = static_cast<int>(frame.intrinsics().height());
        const std::string stem = (dir / (numbered("frame", k) + "_view" + std::to_string(frame.view_id()))).string();
        image_io::write_png(stem + "_rgb.png", {w, h, frame.rgb()});
        image_io::write_png(stem + "_depth.png", image_io::colorize_depth(w, h, frame.depth_m().data()));
        image_io::write_png(stem + "_mask.png", mask_image(w, h, frame.target_mask()));
        for (const char* s : {"_rgb.png", "_depth.png", "_mask.png"}) result.files.push_back(stem + s);
        ++result.frames;
      } else {
        if (!deserialize<msg::GaussianMapPubSubType>(m.data, map)) {
          result.skipped.push_back(where + ": not the CDR of a GaussianMap");
          return;
        }
        if (const std::string why = msg_convert::validate_gaussian_map(map); !why.empty()) {
          result.skipped.push_back(where + ": " + why);
          return;
        }
        const std::string file = (dir / (numbered("map", k) + "_v" + std::to_string(map.map_version()) + ".ply")).string();
        splat::write_3dgs_ply(file, msg_convert::to_splat_map(map));
        result.files.push_back(file);
        ++result.maps;
      }
    });
  }
  return result;
}

}  // namespace agdds::mcap_info
