#include "foxglove_export.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <memory>
#include <stdexcept>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "agdds/base64/base64.hpp"
#include "agdds/mcap/reader.hpp"
#include "agdds/mcap/writer.hpp"
#include "agdds/msg/cameraPubSubTypes.h"
#include "agdds/msg/graspPubSubTypes.h"
#include "agdds/msg/mapPubSubTypes.h"
#include "agdds/msg_convert/map_convert.hpp"
#include "agdds/msg_convert/validate.hpp"
#include "agdds/splat/gaussian_map.hpp"
#include "foxglove_schemas.hpp"
#include "agdds/dds/cdr.hpp"
#include "recorded_messages.hpp"
#include "recording_export.hpp"
#include "topic_filter.hpp"

namespace agdds::mcap_info {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

// Grasp arrows: the head's tip at the grasp point (the tcp), the shaft back along the approach.
constexpr double kArrowShaftM = 0.05, kArrowHeadM = 0.015;
constexpr double kArrowShaftDiameterM = 0.003, kArrowHeadDiameterM = 0.008;

Json time_of(uint64_t ns) { return {{"sec", ns / 1000000000ull}, {"nsec", ns % 1000000000ull}}; }
Json vec3(double x, double y, double z) { return {{"x", x}, {"y", y}, {"z", z}}; }
Json quat(const Eigen::Quaterniond& q) { return {{"x", q.x()}, {"y", q.y()}, {"z", q.z()}, {"w", q.w()}}; }
Json color(double r, double g, double b, double a) { return {{"r", r}, {"g", g}, {"b", b}, {"a", a}}; }

Eigen::Quaterniond quaternion_of(const msg::Quaternion& q) {
  return Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()).normalized();
}
bool finite_pose(const msg::Pose& p) {
  for (double v : {p.position().x(), p.position().y(), p.position().z(), p.orientation().w(), p.orientation().x(),
                   p.orientation().y(), p.orientation().z()})
    if (!std::isfinite(v)) return false;
  const double n = std::hypot(std::hypot(p.orientation().w(), p.orientation().x()),
                              std::hypot(p.orientation().y(), p.orientation().z()));
  return n > 0.5 && n < 1.5;
}

std::string bytes_b64(const void* data, size_t size) { return base64::encode(static_cast<const uint8_t*>(data), size); }

// The arrow of a grasp: Foxglove draws an arrow along its pose's +x, from the pose's origin. Our
// grasp frame approaches along its z axis, so the arrow's frame is the grasp's turned by -90
// degrees about y (x onto z), moved back along the approach by the arrow's length.
Json grasp_arrow(const msg::Pose& grasp, const Json& rgba) {
  const Eigen::Quaterniond q = quaternion_of(grasp.orientation());
  const Eigen::Vector3d approach = q * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d tip(grasp.position().x(), grasp.position().y(), grasp.position().z());
  const Eigen::Vector3d start = tip - (kArrowShaftM + kArrowHeadM) * approach;
  const Eigen::Quaterniond arrow = q * Eigen::Quaterniond(Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitY()));
  return {{"pose", {{"position", vec3(start.x(), start.y(), start.z())}, {"orientation", quat(arrow)}}},
          {"shaft_length", kArrowShaftM},
          {"shaft_diameter", kArrowShaftDiameterM},
          {"head_length", kArrowHeadM},
          {"head_diameter", kArrowHeadDiameterM},
          {"color", rgba}};
}

Json entity(uint64_t t_ns, const std::string& id, Json arrows, const std::vector<std::pair<std::string, std::string>>& metadata) {
  Json meta = Json::array();
  for (const auto& [k, v] : metadata) meta.push_back({{"key", k}, {"value", v}});
  return {{"timestamp", time_of(t_ns)},
          {"frame_id", kFoxgloveWorldFrame},
          {"id", id},
          {"lifetime", time_of(0)},  // 0: until replaced or deleted
          {"frame_locked", false},
          {"metadata", std::move(meta)},
          {"arrows", std::move(arrows)},
          {"cubes", Json::array()},
          {"spheres", Json::array()},
          {"cylinders", Json::array()},
          {"lines", Json::array()},
          {"triangles", Json::array()},
          {"texts", Json::array()},
          {"models", Json::array()}};
}

// A SceneUpdate that first deletes every entity of its topic: each set replaces the last one.
Json scene_update(uint64_t t_ns, Json entities) {
  return {{"deletions", Json::array({{{"timestamp", time_of(t_ns)}, {"type", 1}, {"id", ""}}})}, {"entities", std::move(entities)}};
}

std::string number_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.4g", v);
  return buf;
}

const char* outcome_name(msg::GraspOutcomeKind k) {
  switch (k) {
    case msg::GRASP_SUCCESS: return "success";
    case msg::GRASP_DROP: return "drop";
    case msg::GRASP_FAIL: return "fail";
    case msg::GRASP_INVALID: return "invalid";
  }
  return "unknown";
}

// Writes the output: schemas and channels created when first used, messages in recording order.
class FoxgloveWriter {
 public:
  FoxgloveWriter(const std::string& path, mcap::Compression compression, FoxgloveResult& result)
      : writer_(path, mcap::WriterOptions{"", "agdds_mcap_info --foxglove", compression}), result_(result) {}

  void write(const std::string& topic, const char* schema_name, uint64_t log_time_ns, const Json& message) {
    auto it = channels_.find(topic);
    if (it == channels_.end()) {
      auto s = schemas_.find(schema_name);
      if (s == schemas_.end()) {
        const std::string text = foxglove::schema(schema_name).dump();
        s = schemas_.emplace(schema_name, writer_.add_schema(schema_name, "jsonschema", {text.begin(), text.end()})).first;
      }
      it = channels_.emplace(topic, std::make_pair(writer_.add_channel(s->second, topic, "json"), 0u)).first;
      result_.topics.push_back(topic);
    }
    const std::string text = message.dump();
    writer_.write(it->second.first, it->second.second++, log_time_ns, log_time_ns,
                  reinterpret_cast<const uint8_t*>(text.data()), text.size());
    ++result_.messages;
  }
  void close() { writer_.close(); }

 private:
  mcap::Writer writer_;
  FoxgloveResult& result_;
  std::map<std::string, uint16_t> schemas_;
  std::map<std::string, std::pair<uint16_t, uint32_t>> channels_;  // topic -> (channel id, next sequence)
};

void convert_frame(FoxgloveWriter& out, const std::string& topic, uint64_t t, const msg::RgbdFrame& f) {
  const uint32_t w = f.intrinsics().width(), h = f.intrinsics().height();
  auto image = [&](const char* encoding, uint32_t step, const void* data, size_t size) {
    return Json{{"timestamp", time_of(t)}, {"frame_id", kFoxgloveCameraFrame}, {"width", w}, {"height", h},
                {"encoding", encoding}, {"step", step}, {"data", bytes_b64(data, size)}};
  };
  out.write(topic + "/rgb", foxglove::kRawImage, t, image("rgb8", 3 * w, f.rgb().data(), f.rgb().size()));
  // 32FC1: little-endian float32 metres along the optical axis, as recorded (0 = no return).
  out.write(topic + "/depth", foxglove::kRawImage, t, image("32FC1", 4 * w, f.depth_m().data(), 4 * f.depth_m().size()));
  std::vector<uint8_t> mask(f.target_mask().size());
  std::transform(f.target_mask().begin(), f.target_mask().end(), mask.begin(), [](uint8_t m) { return m ? 255 : 0; });
  out.write(topic + "/mask", foxglove::kRawImage, t, image("mono8", w, mask.data(), mask.size()));

  const auto& k = f.intrinsics();
  out.write(topic + "/calibration", foxglove::kCameraCalibration, t,
            {{"timestamp", time_of(t)},
             {"frame_id", kFoxgloveCameraFrame},
             {"width", w},
             {"height", h},
             {"distortion_model", "plumb_bob"},
             {"D", {0.0, 0.0, 0.0, 0.0, 0.0}},
             {"K", {k.fx(), 0.0, k.cx(), 0.0, k.fy(), k.cy(), 0.0, 0.0, 1.0}},
             {"R", {1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0}},
             {"P", {k.fx(), 0.0, k.cx(), 0.0, 0.0, k.fy(), k.cy(), 0.0, 0.0, 0.0, 1.0, 0.0}}});

  const auto& p = f.camera_pose();
  out.write(kFoxgloveTfTopic, foxglove::kFrameTransform, t,
            {{"timestamp", time_of(t)},
             {"parent_frame_id", kFoxgloveWorldFrame},
             {"child_frame_id", kFoxgloveCameraFrame},
             {"translation", vec3(p.position().x(), p.position().y(), p.position().z())},
             {"rotation", quat(quaternion_of(p.orientation()))}});
}

// Packed points: x y z float32, red green blue alpha uint8, target_probability float32,
// opacity float32 (little endian, as on every machine this builds for).
constexpr uint32_t kPointStride = 24;

void convert_map(FoxgloveWriter& out, const std::string& topic, uint64_t t, const msg::GaussianMap& m) {
  const size_t n = m.num_gaussians();
  std::vector<uint8_t> data(n * kPointStride);
  auto sigmoid = [](float x) { return 1.0f / (1.0f + std::exp(-x)); };
  for (size_t i = 0; i < n; ++i) {
    uint8_t* p = data.data() + i * kPointStride;
    std::memcpy(p, &m.means()[3 * i], 12);
    for (int c = 0; c < 3; ++c) {
      const double v = std::clamp(0.5 + splat::kShC0 * m.colors()[3 * i + c], 0.0, 1.0);
      p[12 + c] = static_cast<uint8_t>(std::lround(255 * v));
    }
    p[15] = 255;
    const float target = sigmoid(m.target_logits()[i]), opacity = sigmoid(m.opacity_logits()[i]);
    std::memcpy(p + 16, &target, 4);
    std::memcpy(p + 20, &opacity, 4);
  }
  Json fields = Json::array();
  auto field = [&](const char* name, uint32_t offset, int type) { fields.push_back({{"name", name}, {"offset", offset}, {"type", type}}); };
  field("x", 0, 7);
  field("y", 4, 7);
  field("z", 8, 7);
  field("red", 12, 1);
  field("green", 13, 1);
  field("blue", 14, 1);
  field("alpha", 15, 1);
  field("target_probability", 16, 7);
  field("opacity", 20, 7);
  out.write(topic + "/means", foxglove::kPointCloud, t,
            {{"timestamp", time_of(t)},
             {"frame_id", kFoxgloveWorldFrame},
             {"pose", {{"position", vec3(0, 0, 0)}, {"orientation", quat(Eigen::Quaterniond::Identity())}}},
             {"point_stride", kPointStride},
             {"fields", std::move(fields)},
             {"data", base64::encode(data)}});
}

// False (with the reason) when a grasp has non-finite numbers or no unit quaternion.
std::string grasp_problem(const msg::Grasp& g) {
  if (!finite_pose(g.pose())) return "a grasp pose is not finite or its quaternion is not a unit one";
  if (!std::isfinite(g.p_success()) || !std::isfinite(g.width_m())) return "a grasp's p_success or width is not finite";
  return "";
}

void convert_grasps(FoxgloveWriter& out, const std::string& topic, uint64_t t, const msg::GraspSet& set) {
  Json entities = Json::array();
  for (size_t i = 0; i < set.grasps().size(); ++i) {
    const msg::Grasp& g = set.grasps()[i];
    const double p = std::clamp(g.p_success(), 0.0, 1.0);
    entities.push_back(entity(t, "grasp_" + std::to_string(i), Json::array({grasp_arrow(g.pose(), color(1 - p, p, 0.1, 1))}),
                              {{"rank", std::to_string(i)},
                               {"p_success", number_text(g.p_success())},
                               {"p_failure", number_text(g.p_failure())},
                               {"width_m", number_text(g.width_m())},
                               {"energy", number_text(g.energy())},
                               {"map_version", std::to_string(set.map_version())},
                               {"episode_id", set.episode_id().to_string()}}));
  }
  out.write(topic + "/grasps", foxglove::kSceneUpdate, t, scene_update(t, std::move(entities)));
}

void convert_outcome(FoxgloveWriter& out, const std::string& topic, uint64_t t, const msg::GraspOutcome& o) {
  Json entities = Json::array();
  if (o.executed_index() >= 0) {
    const Json rgba = o.outcome() == msg::GRASP_SUCCESS ? color(0.1, 0.9, 0.2, 1)
                      : o.outcome() == msg::GRASP_DROP  ? color(1.0, 0.6, 0.0, 1)
                                                        : color(0.9, 0.1, 0.1, 1);
    entities.push_back(entity(t, "executed", Json::array({grasp_arrow(o.executed().pose(), rgba)}),
                              {{"outcome", outcome_name(o.outcome())},
                               {"executed_index", std::to_string(o.executed_index())},
                               {"p_success", number_text(o.executed().p_success())},
                               {"target_lift_m", number_text(o.target_lift_m())},
                               {"episode_id", o.episode_id().to_string()},
                               {"details", o.details().to_string()}}));
  }
  out.write(topic + "/executed", foxglove::kSceneUpdate, t, scene_update(t, std::move(entities)));
}

}  // namespace

FoxgloveResult export_foxglove(const std::vector<std::string>& files, const FoxgloveOptions& options) {
  FoxgloveResult result;
  const fs::path out_path(options.output_file);
  const fs::path tmp = out_path.string() + ".tmp";
  try {
    FoxgloveWriter out(tmp.string(), options.compression, result);
    std::map<std::string, uint64_t> index_of_topic;
    for (const std::string& path : files) {
      const mcap::Reader reader(path);
      std::map<uint16_t, std::pair<std::string, std::string>> selected;  // channel id -> (topic, type)
      for (const auto& [id, ch] : reader.channels()) {
        const std::string type = recorded_type(reader, ch);
        if (ch.message_encoding != "cdr" ||
            (type != kRgbdFrameType && type != kGaussianMapType && type != kGraspSetType && type != kGraspOutcomeType))
          continue;
        if (recorder::topic_selected(ch.topic, options.include, options.exclude)) selected[id] = {ch.topic, type};
      }
      msg::RgbdFrame frame;
      msg::GaussianMap map;
      msg::GraspSet grasps;
      msg::GraspOutcome outcome;
      reader.for_each_message([&](const mcap::Message& m) {
        auto it = selected.find(m.channel_id);
        if (it == selected.end()) return;
        const auto& [topic, type] = it->second;
        const std::string out_topic = topic.front() == '/' ? topic : "/" + topic;
        const std::string where = topic + " message " + std::to_string(index_of_topic[topic]++) + " (" + path + ")";
        const uint64_t t = m.log_time_ns;
        if (type == kRgbdFrameType) {
          if (!dds::from_cdr<msg::RgbdFramePubSubType>(m.data, frame))
            return result.skipped.push_back(where + ": not the CDR of an RgbdFrame");
          if (const std::string why = msg_convert::validate_rgbd_frame(frame); !why.empty())
            return result.skipped.push_back(where + ": " + why);
          convert_frame(out, out_topic, t, frame);
          ++result.frames;
        } else if (type == kGaussianMapType) {
          if (!dds::from_cdr<msg::GaussianMapPubSubType>(m.data, map))
            return result.skipped.push_back(where + ": not the CDR of a GaussianMap");
          if (const std::string why = msg_convert::validate_gaussian_map(map); !why.empty())
            return result.skipped.push_back(where + ": " + why);
          convert_map(out, out_topic, t, map);
          ++result.maps;
        } else if (type == kGraspSetType) {
          if (!dds::from_cdr<msg::GraspSetPubSubType>(m.data, grasps))
            return result.skipped.push_back(where + ": not the CDR of a GraspSet");
          if (grasps.reply().status() != msg::STATUS_OK) return;  // an error reply carries no grasps
          for (const msg::Grasp& g : grasps.grasps())
            if (const std::string why = grasp_problem(g); !why.empty()) return result.skipped.push_back(where + ": " + why);
          convert_grasps(out, out_topic, t, grasps);
          ++result.grasp_sets;
        } else {
          if (!dds::from_cdr<msg::GraspOutcomePubSubType>(m.data, outcome))
            return result.skipped.push_back(where + ": not the CDR of a GraspOutcome");
          if (outcome.reply().status() != msg::STATUS_OK) return;
          if (outcome.executed_index() >= 0)
            if (const std::string why = grasp_problem(outcome.executed()); !why.empty())
              return result.skipped.push_back(where + ": " + why);
          convert_outcome(out, out_topic, t, outcome);
          ++result.outcomes;
        }
      });
    }
    out.close();
  } catch (...) {
    std::error_code ignored;
    fs::remove(tmp, ignored);  // no half file left behind
    throw;
  }
  std::error_code ec;
  fs::rename(tmp, out_path, ec);
  if (ec) throw std::runtime_error("cannot rename " + tmp.string() + " to " + out_path.string() + ": " + ec.message());
  return result;
}

}  // namespace agdds::mcap_info
