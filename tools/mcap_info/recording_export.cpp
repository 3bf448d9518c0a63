#include "recording_export.hpp"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "agdds/image_io/image_io.hpp"
#include "agdds/mcap/reader.hpp"
#include "agdds/msg/cameraPubSubTypes.h"
#include "agdds/msg/mapPubSubTypes.h"
#include "agdds/msg_convert/convert.hpp"
#include "agdds/msg_convert/map_convert.hpp"
#include "agdds/msg_convert/validate.hpp"
#include "agdds/splat/ply_io.hpp"
#include "agdds/dds/cdr.hpp"
#include "recorded_messages.hpp"
#include "topic_filter.hpp"

namespace agdds::mcap_info {
namespace {

namespace fs = std::filesystem;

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

// Camera-to-world for nerfstudio / instant-ngp: our world_T_camera has an OpenCV optical camera
// (x right, y down, z forward); theirs is OpenGL (x right, y up, z back). Negating the camera's y
// and z axes (the columns 1 and 2 of the rotation) converts one into the other, both ways.
nlohmann::ordered_json nerfstudio_transform(const msg::Pose& world_T_camera) {
  Eigen::Matrix4d m = msg_convert::to_pose(world_T_camera).matrix();
  m.block<3, 2>(0, 1) *= -1.0;  // the rotation's columns only: the last row stays 0 0 0 1
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (int r = 0; r < 4; ++r) rows.push_back({m(r, 0), m(r, 1), m(r, 2), m(r, 3)});
  return rows;
}

// The nerfstudio intrinsics of a frame (no distortion: our renderer is an ideal pinhole).
nlohmann::ordered_json nerfstudio_intrinsics(const msg::CameraIntrinsics& k) {
  return {{"fl_x", k.fx()}, {"fl_y", k.fy()}, {"cx", k.cx()}, {"cy", k.cy()}, {"w", k.width()}, {"h", k.height()}};
}

// Writes the file through a temporary name, so a failed write leaves no half file of that name.
void write_text(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    f << text;
    f.close();
    if (!f) throw std::runtime_error("cannot write " + tmp.string());
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) throw std::runtime_error("cannot rename " + tmp.string() + " to " + path.string() + ": " + ec.message());
}

}  // namespace

ExportResult export_recording(const std::vector<std::string>& files, const ExportOptions& options) {
  ExportResult result;
  std::map<std::string, uint64_t> index_of_topic;  // messages of each exported topic so far
  const fs::path out_dir(options.output_dir);
  nlohmann::ordered_json transforms_frames = nlohmann::ordered_json::array();
  nlohmann::ordered_json camera;  // the first exported frame's intrinsics: the file's top level
  for (const std::string& path : files) {
    const mcap::Reader reader(path);
    std::map<uint16_t, std::pair<std::string, std::string>> exported;  // channel id -> (topic, type)
    for (const auto& [id, ch] : reader.channels()) {
      const std::string type = recorded_type(reader, ch);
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
        if (!dds::from_cdr<msg::RgbdFramePubSubType>(m.data, frame)) {
          result.skipped.push_back(where + ": not the CDR of an RgbdFrame");
          return;
        }
        if (const std::string why = msg_convert::validate_rgbd_frame(frame); !why.empty()) {
          result.skipped.push_back(where + ": " + why);
          return;
        }
        const int w = static_cast<int>(frame.intrinsics().width()), h = static_cast<int>(frame.intrinsics().height());
        const std::string name = numbered("frame", k) + "_view" + std::to_string(frame.view_id());
        const std::string stem = (dir / name).string();
        image_io::write_png(stem + "_rgb.png", {w, h, frame.rgb()});
        image_io::write_png(stem + "_depth.png", image_io::colorize_depth(w, h, frame.depth_m().data()));
        image_io::write_png16(stem + "_depth_mm.png", w, h, image_io::depth_to_mm(w, h, frame.depth_m().data()));
        image_io::write_png(stem + "_mask.png", mask_image(w, h, frame.target_mask()));
        for (const char* s : {"_rgb.png", "_depth.png", "_depth_mm.png", "_mask.png"}) result.files.push_back(stem + s);
        ++result.frames;

        // Paths in transforms.json are relative to its folder (output_dir), with '/' on every OS.
        const std::string rel = dir_name + "/" + name;
        nlohmann::ordered_json entry = {{"file_path", rel + "_rgb.png"},
                                {"depth_file_path", rel + "_depth_mm.png"},
                                {"transform_matrix", nerfstudio_transform(frame.camera_pose())},
                                {"view_id", frame.view_id()},
                                {"episode_id", frame.episode_id().to_string()},
                                {"topic", topic},
                                {"message_index", k},
                                {"log_time_ns", m.log_time_ns}};
        const nlohmann::ordered_json intrinsics = nerfstudio_intrinsics(frame.intrinsics());
        if (camera.is_null()) camera = intrinsics;
        if (intrinsics != camera) entry.update(intrinsics);  // nerfstudio takes per-frame intrinsics too
        transforms_frames.push_back(std::move(entry));
        const std::string episode = frame.episode_id().to_string();
        if (std::find(result.episodes.begin(), result.episodes.end(), episode) == result.episodes.end())
          result.episodes.push_back(episode);
      } else {
        if (!dds::from_cdr<msg::GaussianMapPubSubType>(m.data, map)) {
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
  if (!transforms_frames.empty()) {
    nlohmann::ordered_json doc = {{"camera_model", "OPENCV"}};
    doc.update(camera);
    for (const char* d : {"k1", "k2", "p1", "p2"}) doc[d] = 0.0;
    // Our own keys (nerfstudio ignores keys it does not know): what the numbers mean.
    doc["agdds_depth_unit_m"] = 0.001;
    doc["agdds_camera_convention"] =
        "transform_matrix is camera-to-world with an OpenGL camera (x right, y up, z back); the recorded "
        "world_T_camera (OpenCV optical: x right, y down, z forward) is transform_matrix * diag(1, -1, -1, 1)";
    doc["frames"] = std::move(transforms_frames);
    const fs::path file = out_dir / kTransformsFile;
    write_text(file, doc.dump(2) + "\n");
    result.transforms_file = file.string();
    result.files.push_back(file.string());
  }
  return result;
}

}  // namespace agdds::mcap_info
