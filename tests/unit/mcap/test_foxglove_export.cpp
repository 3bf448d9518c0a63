// agdds_mcap_info --foxglove as a process on a recording of our writer: frames, a map, a grasp
// set and a grasp outcome become Foxglove RawImage / CameraCalibration / FrameTransform /
// PointCloud / SceneUpdate messages (JSON), read back with our MCAP reader and checked value by
// value against the recorded messages. Then, where the npm packages of tests/node are
// installed, the same files are read with @mcap/core and every message validated against the
// published @foxglove/schemas (tests/node/validate_foxglove.cjs), as Foxglove itself would read them.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <nlohmann/json.hpp>

#include "agdds/base64/base64.hpp"
#include "agdds/mcap/reader.hpp"
#include "agdds/msg/graspPubSubTypes.h"
#include "recording_fixtures.hpp"

namespace agdds {
namespace {

namespace fs = std::filesystem;
using namespace testing_recordings;
using nlohmann::json;

constexpr double kShC0 = 0.28209479177387814;

msg::Grasp make_grasp(double p_success, const Eigen::Vector3d& at, const Eigen::Quaterniond& q) {
  msg::Grasp g;
  g.pose().position().x(at.x());
  g.pose().position().y(at.y());
  g.pose().position().z(at.z());
  g.pose().orientation().w(q.w());
  g.pose().orientation().x(q.x());
  g.pose().orientation().y(q.y());
  g.pose().orientation().z(q.z());
  g.width_m(0.04);
  g.p_success(p_success);
  g.p_failure(0.1);
  g.energy(-1.5);
  return g;
}

const Eigen::Quaterniond kTilted(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()));

msg::GraspSet make_grasp_set() {
  msg::GraspSet s;
  s.reply().status(msg::STATUS_OK);
  s.episode_id("ep1");
  s.map_version(7);
  s.grasps().push_back(make_grasp(0.9, {0.5, 0.0, 0.05}, kTilted));
  s.grasps().push_back(make_grasp(0.4, {0.45, 0.02, 0.06}, Eigen::Quaterniond::Identity()));
  s.grasps().push_back(make_grasp(0.0, {0.4, -0.02, 0.07}, Eigen::Quaterniond::Identity()));
  return s;
}

msg::GraspOutcome make_outcome() {
  msg::GraspOutcome o;
  o.reply().status(msg::STATUS_OK);
  o.episode_id("ep1");
  o.outcome(msg::GRASP_SUCCESS);
  o.executed_index(0);
  o.executed(make_grasp(0.9, {0.5, 0.0, 0.05}, kTilted));
  o.target_lift_m(0.1);
  return o;
}

struct Channels {
  Recording base;
  uint16_t grasps, outcome;
};

Channels add_all_channels(mcap::Writer& w) {
  Channels c{add_channels(w), 0, 0};
  const uint16_t gs = w.add_schema("agdds::msg::GraspSet", "omgidl", {'x'});
  const uint16_t go = w.add_schema("agdds::msg::GraspOutcome", "omgidl", {'x'});
  c.grasps = w.add_channel(gs, "ag/inference/sample/reply", "cdr", {{"type_name", "agdds::msg::GraspSet"}});
  c.outcome = w.add_channel(go, "ag/arm_sim/grasp_execute/reply", "cdr", {{"type_name", "agdds::msg::GraspOutcome"}});
  return c;
}

constexpr uint64_t kT0 = 1'700'000'000'123'456'789ull;

// Frames 3 and 4, the map, the grasp set, the outcome and a bench message, 1 ms apart.
void write_episode(const fs::path& file) {
  mcap::Writer w(file.string());
  const Channels ch = add_all_channels(w);
  uint64_t t = kT0;
  for (uint32_t v : {3u, 4u}) {
    msg::RgbdFrame f = make_frame(v);
    f.camera_pose().position().x(0.1 * v);
    f.camera_pose().position().z(0.4);
    const Eigen::Quaterniond q(Eigen::AngleAxisd(0.3 * v, Eigen::Vector3d::UnitX()));
    f.camera_pose().orientation().w(q.w());
    f.camera_pose().orientation().x(q.x());
    const auto bytes = dds::to_cdr<msg::RgbdFramePubSubType>(f);
    w.write(ch.base.frames, v, t, t, bytes.data(), bytes.size());
    t += 1'000'000;
  }
  msg::GaussianMap m = make_map();
  const auto map_bytes = dds::to_cdr<msg::GaussianMapPubSubType>(m);
  w.write(ch.base.map, 0, t, t, map_bytes.data(), map_bytes.size());
  t += 1'000'000;
  msg::GraspSet gs = make_grasp_set();
  const auto gs_bytes = dds::to_cdr<msg::GraspSetPubSubType>(gs);
  w.write(ch.grasps, 0, t, t, gs_bytes.data(), gs_bytes.size());
  t += 1'000'000;
  msg::GraspOutcome go = make_outcome();
  const auto go_bytes = dds::to_cdr<msg::GraspOutcomePubSubType>(go);
  w.write(ch.outcome, 0, t, t, go_bytes.data(), go_bytes.size());
  const uint8_t junk[8] = {0, 1, 0, 0, 1, 2, 3, 4};
  w.write(ch.base.other, 0, t, t, junk, sizeof(junk));
  w.close();
}

struct Converted {
  std::map<std::string, std::string> schema_of_topic;  // topic -> schema name
  std::map<std::string, std::vector<std::pair<uint64_t, json>>> messages;  // topic -> (log time, message)
};

Converted read_converted(const fs::path& file) {
  Converted c;
  const mcap::Reader r(file.string());
  for (const auto& [id, ch] : r.channels()) {
    EXPECT_EQ(ch.message_encoding, "json") << ch.topic;
    const auto& s = r.schemas().at(ch.schema_id);
    EXPECT_EQ(s.encoding, "jsonschema") << ch.topic;
    const json schema = json::parse(std::string(s.data.begin(), s.data.end()));
    EXPECT_EQ(schema.at("title"), s.name) << ch.topic;
    c.schema_of_topic[ch.topic] = s.name;
  }
  r.for_each_message([&](const mcap::Message& m) {
    c.messages[r.channels().at(m.channel_id).topic].push_back(
        {m.log_time_ns, json::parse(std::string(m.data.begin(), m.data.end()))});
  });
  return c;
}

float float_at(const std::vector<uint8_t>& bytes, size_t offset) {
  float v;
  std::memcpy(&v, bytes.data() + offset, 4);
  return v;
}

// Runs tests/node/validate_foxglove.cjs on `file` when its npm packages are installed.
void validate_with_foxglove_packages(const fs::path& file, const std::string& expected_counts, const fs::path& dir) {
  const fs::path pkg(AGDDS_NODE_PACKAGES_DIR);
  if (!fs::is_directory(pkg / "node_modules" / "@foxglove" / "schemas") || std::system("node --version > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "the npm packages of " << pkg << " are not installed (tools/install-deps.sh runs npm ci there; "
                 << "it needs node and the npm registry): the published-schema check did not run";
  const std::string cmd = "cd '" + pkg.string() + "' && node validate_foxglove.cjs '" + file.string() + "' " + expected_counts +
                          " > '" + (dir / "node.txt").string() + "' 2>&1";
  const int rc = std::system(cmd.c_str());
  const std::string out = read_text(dir / "node.txt");
  EXPECT_EQ(rc, 0) << out;
  EXPECT_NE(out.find("ok: "), std::string::npos) << out;
}

TEST(FoxgloveExport, FramesMapsAndGraspsBecomeWellKnownMessagesWithTheRecordedValues) {
  const fs::path dir = temp_dir("foxglove");
  write_episode(dir / "episode.mcap");
  std::string out;
  ASSERT_EQ(run_info("'" + (dir / "episode.mcap").string() + "' --foxglove '" + (dir / "fox.mcap").string() + "'", dir, &out), 0)
      << out;
  EXPECT_NE(out.find("2 frames, 1 maps, 1 grasp sets, 1 grasp outcomes -> 13 messages on 8 topics, 0 skipped"),
            std::string::npos)
      << out;
  EXPECT_FALSE(fs::exists(dir / "fox.mcap.tmp"));
  const Converted c = read_converted(dir / "fox.mcap");

  const std::string cam = "/ag/camera/frames";
  const std::map<std::string, std::string> expected_schemas = {
      {cam + "/rgb", "foxglove.RawImage"},          {cam + "/depth", "foxglove.RawImage"},
      {cam + "/mask", "foxglove.RawImage"},         {cam + "/calibration", "foxglove.CameraCalibration"},
      {"/tf", "foxglove.FrameTransform"},           {"/ag/mapping/map/means", "foxglove.PointCloud"},
      {"/ag/inference/sample/reply/grasps", "foxglove.SceneUpdate"},
      {"/ag/arm_sim/grasp_execute/reply/executed", "foxglove.SceneUpdate"}};
  EXPECT_EQ(c.schema_of_topic, expected_schemas);

  // Images: the recorded bytes, in the camera frame, at the recording's log time.
  ASSERT_EQ(c.messages.at(cam + "/rgb").size(), 2u);
  for (int i = 0; i < 2; ++i) {
    const msg::RgbdFrame f = make_frame(3 + i);
    const auto& [t, rgb] = c.messages.at(cam + "/rgb")[i];
    EXPECT_EQ(t, kT0 + i * 1'000'000ull);
    EXPECT_EQ(rgb["timestamp"]["sec"], t / 1'000'000'000ull);
    EXPECT_EQ(rgb["timestamp"]["nsec"], t % 1'000'000'000ull);
    EXPECT_EQ(rgb["frame_id"], "camera");
    EXPECT_EQ(rgb["encoding"], "rgb8");
    EXPECT_EQ(rgb["width"], kW);
    EXPECT_EQ(rgb["step"], 3 * kW);
    EXPECT_EQ(base64::decode(rgb["data"].get<std::string>()), std::vector<uint8_t>(f.rgb().begin(), f.rgb().end()));

    const json& depth = c.messages.at(cam + "/depth")[i].second;
    EXPECT_EQ(depth["encoding"], "32FC1");
    EXPECT_EQ(depth["step"], 4 * kW);
    const std::vector<uint8_t> d = base64::decode(depth["data"].get<std::string>());
    ASSERT_EQ(d.size(), 4u * kW * kH);
    for (int p = 0; p < kW * kH; ++p) EXPECT_EQ(float_at(d, 4 * p), f.depth_m()[p]) << "pixel " << p;

    const json& mask = c.messages.at(cam + "/mask")[i].second;
    EXPECT_EQ(mask["encoding"], "mono8");
    const std::vector<uint8_t> mk = base64::decode(mask["data"].get<std::string>());
    ASSERT_EQ(mk.size(), static_cast<size_t>(kW * kH));
    for (int p = 0; p < kW * kH; ++p) EXPECT_EQ(mk[p], f.target_mask()[p] ? 255 : 0);

    const json& cal = c.messages.at(cam + "/calibration")[i].second;
    EXPECT_EQ(cal["K"], json({10.0, 0.0, 4.0, 0.0, 10.0, 3.0, 0.0, 0.0, 1.0}));
    EXPECT_EQ(cal["frame_id"], "camera");

    // The camera transform: world -> camera is the recorded world_T_camera (OpenCV optical frame).
    const json& tf = c.messages.at("/tf")[i].second;
    EXPECT_EQ(c.messages.at("/tf")[i].first, t);
    EXPECT_EQ(tf["parent_frame_id"], "world");
    EXPECT_EQ(tf["child_frame_id"], "camera");
    EXPECT_DOUBLE_EQ(tf["translation"]["x"].get<double>(), 0.1 * (3 + i));
    EXPECT_DOUBLE_EQ(tf["translation"]["z"].get<double>(), 0.4);
    const Eigen::Quaterniond q(Eigen::AngleAxisd(0.3 * (3 + i), Eigen::Vector3d::UnitX()));
    EXPECT_NEAR(tf["rotation"]["w"].get<double>(), q.w(), 1e-12);
    EXPECT_NEAR(tf["rotation"]["x"].get<double>(), q.x(), 1e-12);
  }

  // The map: one point per Gaussian at its mean, colour from the SH DC term, target probability
  // and opacity as sigmoids of the logits.
  const json& cloud = c.messages.at("/ag/mapping/map/means").at(0).second;
  EXPECT_EQ(cloud["frame_id"], "world");
  const int stride = cloud["point_stride"].get<int>();
  std::map<std::string, std::pair<int, int>> fields;  // name -> (offset, type)
  for (const json& f : cloud["fields"]) fields[f["name"].get<std::string>()] = {f["offset"].get<int>(), f["type"].get<int>()};
  for (const char* n : {"x", "y", "z", "target_probability", "opacity"}) EXPECT_EQ(fields.at(n).second, 7) << n;
  for (const char* n : {"red", "green", "blue", "alpha"}) EXPECT_EQ(fields.at(n).second, 1) << n;
  const std::vector<uint8_t> pts = base64::decode(cloud["data"].get<std::string>());
  const msg::GaussianMap m = make_map();
  ASSERT_EQ(pts.size(), static_cast<size_t>(2 * stride));
  for (int i = 0; i < 2; ++i) {
    const size_t at = static_cast<size_t>(i * stride);
    EXPECT_EQ(float_at(pts, at + fields["x"].first), m.means()[3 * i]);
    EXPECT_EQ(float_at(pts, at + fields["y"].first), m.means()[3 * i + 1]);
    EXPECT_EQ(float_at(pts, at + fields["z"].first), m.means()[3 * i + 2]);
    const char* names[3] = {"red", "green", "blue"};
    for (int ch = 0; ch < 3; ++ch) {
      const double v = std::clamp(0.5 + kShC0 * m.colors()[3 * i + ch], 0.0, 1.0);
      EXPECT_EQ(pts[at + fields[names[ch]].first], std::lround(255 * v)) << "Gaussian " << i << " " << names[ch];
    }
    EXPECT_NEAR(float_at(pts, at + fields["target_probability"].first), 1 / (1 + std::exp(-m.target_logits()[i])), 1e-6);
    EXPECT_NEAR(float_at(pts, at + fields["opacity"].first), 1 / (1 + std::exp(-m.opacity_logits()[i])), 1e-6);
  }

  // Grasps: each set replaces the last (delete all, then one entity per grasp). The arrow lies
  // along the grasp's approach axis (its z) and its tip is the grasp point; colour by p_S.
  const json& update = c.messages.at("/ag/inference/sample/reply/grasps").at(0).second;
  EXPECT_EQ(update["deletions"].size(), 1u);
  EXPECT_EQ(update["deletions"][0]["type"], 1);
  ASSERT_EQ(update["entities"].size(), 3u);
  const msg::GraspSet gs = make_grasp_set();
  for (size_t k = 0; k < 3; ++k) {
    const json& e = update["entities"][k];
    EXPECT_EQ(e["frame_id"], "world");
    EXPECT_EQ(e["id"], "grasp_" + std::to_string(k));
    ASSERT_EQ(e["arrows"].size(), 1u);
    const json& a = e["arrows"][0];
    const json& o = a["pose"]["orientation"];
    const json& s0 = a["pose"]["position"];
    const Eigen::Quaterniond q(o["w"].get<double>(), o["x"].get<double>(), o["y"].get<double>(), o["z"].get<double>());
    const Eigen::Vector3d start(s0["x"].get<double>(), s0["y"].get<double>(), s0["z"].get<double>());
    const double length = a["shaft_length"].get<double>() + a["head_length"].get<double>();
    const Eigen::Vector3d tip = start + length * (q * Eigen::Vector3d::UnitX());
    const msg::Pose& p = gs.grasps()[k].pose();
    EXPECT_LT((tip - Eigen::Vector3d(p.position().x(), p.position().y(), p.position().z())).norm(), 1e-9) << k;
    const Eigen::Quaterniond g(p.orientation().w(), p.orientation().x(), p.orientation().y(), p.orientation().z());
    EXPECT_LT(((q * Eigen::Vector3d::UnitX()) - (g * Eigen::Vector3d::UnitZ())).norm(), 1e-9) << k;
    EXPECT_NEAR(a["color"]["g"].get<double>(), gs.grasps()[k].p_success(), 1e-12);
    EXPECT_NEAR(a["color"]["r"].get<double>(), 1 - gs.grasps()[k].p_success(), 1e-12);
    bool has_p = false;
    for (const json& kv : e["metadata"]) has_p |= kv["key"] == "p_success";
    EXPECT_TRUE(has_p);
  }
  const json& executed = c.messages.at("/ag/arm_sim/grasp_execute/reply/executed").at(0).second;
  ASSERT_EQ(executed["entities"].size(), 1u);
  std::map<std::string, std::string> meta;
  for (const json& kv : executed["entities"][0]["metadata"]) meta[kv["key"].get<std::string>()] = kv["value"].get<std::string>();
  EXPECT_EQ(meta["outcome"], "success");
  EXPECT_EQ(meta["executed_index"], "0");

  // Foxglove's own reading: the default (zstd) file and an uncompressed one.
  ASSERT_EQ(run_info("'" + (dir / "episode.mcap").string() + "' --foxglove '" + (dir / "fox_plain.mcap").string() +
                         "' --foxglove-compression none",
                     dir, &out),
            0)
      << out;
  const std::string counts = "'" + cam + "/rgb=2' '/tf=2' '/ag/mapping/map/means=1' '/ag/inference/sample/reply/grasps=1'";
  validate_with_foxglove_packages(dir / "fox.mcap", counts, dir);
  validate_with_foxglove_packages(dir / "fox_plain.mcap", counts, dir);
}

TEST(FoxgloveExport, ABadGraspSetIsSkippedWithItsReasonAndFiltersSelectTopics) {
  const fs::path dir = temp_dir("foxglove_bad");
  {
    mcap::Writer w((dir / "rec.mcap").string());
    const Channels ch = add_all_channels(w);
    msg::GraspSet gs = make_grasp_set();
    gs.grasps()[1].pose().position().y(std::nan(""));
    const auto bytes = dds::to_cdr<msg::GraspSetPubSubType>(gs);
    w.write(ch.grasps, 0, kT0, kT0, bytes.data(), bytes.size());
    msg::RgbdFrame f = make_frame(1);
    const auto fb = dds::to_cdr<msg::RgbdFramePubSubType>(f);
    w.write(ch.base.frames, 0, kT0 + 1, kT0 + 1, fb.data(), fb.size());
    w.close();
  }
  std::string out;
  EXPECT_EQ(run_info("'" + (dir / "rec.mcap").string() + "' --foxglove '" + (dir / "fox.mcap").string() + "'", dir, &out), 1)
      << out;
  EXPECT_NE(out.find("skipped ag/inference/sample/reply message 0"), std::string::npos) << out;
  EXPECT_NE(out.find("not finite"), std::string::npos) << out;
  Converted c = read_converted(dir / "fox.mcap");
  EXPECT_EQ(c.messages.count("/ag/inference/sample/reply/grasps"), 0u);
  EXPECT_EQ(c.messages.at("/ag/camera/frames/rgb").size(), 1u) << "the rest is still converted";

  ASSERT_EQ(run_info("'" + (dir / "rec.mcap").string() + "' --foxglove '" + (dir / "only.mcap").string() +
                         "' --exclude 'ag/inference/*'",
                     dir, &out),
            0)
      << out;
  c = read_converted(dir / "only.mcap");
  EXPECT_EQ(c.messages.size(), 5u) << "rgb, depth, mask, calibration and /tf of the one frame";

  // A missing output folder is refused before anything is read.
  EXPECT_EQ(run_info("'" + (dir / "rec.mcap").string() + "' --foxglove '" + (dir / "no" / "fox.mcap").string() + "'", dir, &out),
            1);
  EXPECT_NE(out.find("does not exist"), std::string::npos) << out;
  EXPECT_EQ(run_info("'" + (dir / "rec.mcap").string() + "' --foxglove-compression zstd", dir, &out), 2) << out;
}

}  // namespace
}  // namespace agdds
