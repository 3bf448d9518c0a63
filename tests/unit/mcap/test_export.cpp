// agdds_mcap_info as a process on files of our MCAP writer: one summary over the parts of a
// recording (several files or their directory), and --export of RgbdFrame messages to PNG
// (pixels read back with OpenCV), metric depth (16-bit PNG in mm, read back with OpenCV's
// IMREAD_UNCHANGED) and a nerfstudio transforms.json (read back with nlohmann json, poses
// converted back from the OpenGL camera), and of GaussianMap messages to a 3DGS .ply (read back
// with splat::read_3dgs_ply). A frame that fails validation is skipped with its reason.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "agdds/geometry/se3.hpp"
#include "agdds/mcap/writer.hpp"
#include "agdds/msg/cameraPubSubTypes.h"
#include "agdds/msg/mapPubSubTypes.h"
#include "agdds/splat/ply_io.hpp"
#include "recording_fixtures.hpp"

namespace agdds {
namespace {

namespace fs = std::filesystem;
using namespace testing_recordings;

// Two parts: frames 0 and 1 and a bench message in the first, an invalid frame, the map and
// frame 2 in the second. The export numbers a topic's messages over the whole recording.
TEST(McapExport, FramesToPngAndMapsToPlyAcrossParts) {
  const fs::path dir = temp_dir("export");
  const fs::path rec = dir / "rec";
  fs::create_directories(rec);
  uint64_t t = 1'700'000'000'000'000'000ull;
  auto next_t = [&t] { return t += 1000000; };  // log time; publish time is the previous t
  {
    mcap::Writer w((rec / "run_0000.mcap").string());
    const Recording ch = add_channels(w);
    for (uint32_t v : {0u, 1u}) {
      msg::RgbdFrame f = make_frame(v);
      const auto bytes = dds::to_cdr<msg::RgbdFramePubSubType>(f);
      w.write(ch.frames, v, next_t(), t, bytes.data(), bytes.size());
    }
    const uint8_t junk[8] = {0, 1, 0, 0, 1, 2, 3, 4};
    w.write(ch.other, 0, next_t(), t, junk, sizeof(junk));
    w.close();
  }
  {
    mcap::Writer w((rec / "run_0001.mcap").string());
    const Recording ch = add_channels(w);
    msg::RgbdFrame bad = make_frame(9);
    bad.depth_m().resize(3);
    auto bytes = dds::to_cdr<msg::RgbdFramePubSubType>(bad);
    w.write(ch.frames, 2, next_t(), t, bytes.data(), bytes.size());
    msg::GaussianMap m = make_map();
    bytes = dds::to_cdr<msg::GaussianMapPubSubType>(m);
    w.write(ch.map, 0, next_t(), t, bytes.data(), bytes.size());
    msg::RgbdFrame f = make_frame(2);
    bytes = dds::to_cdr<msg::RgbdFramePubSubType>(f);
    w.write(ch.frames, 3, next_t(), t, bytes.data(), bytes.size());
    w.close();
  }
  const fs::path out_dir = dir / "out";
  std::string out;
  EXPECT_EQ(run_info("'" + rec.string() + "' --export '" + out_dir.string() + "'", dir, &out), 1)
      << "a skipped message makes the exit code 1; output:\n" << out;
  EXPECT_NE(out.find("3 frames (4 PNGs each), 1 maps (.ply), 1 skipped"), std::string::npos) << out;
  EXPECT_NE(out.find("transforms.json (nerfstudio layout, 3 frames of 1 episode)"), std::string::npos) << out;
  EXPECT_NE(out.find("ag/camera/frames message 2"), std::string::npos) << out;
  EXPECT_NE(out.find("depth_m has 3 values"), std::string::npos) << out;
  EXPECT_NE(out.find("Messages:          6"), std::string::npos) << "one summary over both parts:\n" << out;
  EXPECT_NE(out.find("Topic: ag/camera/frames | Type: agdds::msg::RgbdFrame | Count: 4"), std::string::npos) << out;

  const fs::path frames = out_dir / "ag_camera_frames";
  for (const std::string stem : {"frame_00000_view0", "frame_00001_view1", "frame_00003_view2"}) {
    const cv::Mat rgb = cv::imread((frames / (stem + "_rgb.png")).string(), cv::IMREAD_UNCHANGED);
    ASSERT_FALSE(rgb.empty()) << stem;
    EXPECT_EQ(rgb.cols, kW);
    EXPECT_EQ(rgb.rows, kH);
    const uint8_t view = static_cast<uint8_t>(stem.back() - '0');
    const cv::Vec3b px = rgb.at<cv::Vec3b>(5, 7);  // row 5, column 7, stored BGR
    EXPECT_EQ(px[2], 30 * 7);
    EXPECT_EQ(px[1], 40 * 5);
    EXPECT_EQ(px[0], 100 + view);

    const cv::Mat depth = cv::imread((frames / (stem + "_depth.png")).string(), cv::IMREAD_UNCHANGED);
    ASSERT_EQ(depth.cols, kW);
    ASSERT_EQ(depth.rows, kH);
    EXPECT_EQ(depth.at<cv::Vec3b>(0, 0), cv::Vec3b(0, 0, 0)) << "no return is black";
    EXPECT_NE(depth.at<cv::Vec3b>(1, 0), cv::Vec3b(0, 0, 0));
    EXPECT_NE(depth.at<cv::Vec3b>(1, 1), depth.at<cv::Vec3b>(1, 7)) << "near and far get different colours";
    EXPECT_EQ(depth.at<cv::Vec3b>(1, 3), depth.at<cv::Vec3b>(4, 3)) << "same depth, same colour";
    // The one colour map of every tool (image_io::colorize_depth): near is warm. BGR: red is [2].
    auto warmth = [&](int x) { const cv::Vec3b p = depth.at<cv::Vec3b>(1, x); return int(p[2]) - int(p[0]); };
    EXPECT_GT(warmth(1), warmth(7)) << "near (x = 1, 0.6 m) must be redder than far (x = 7, 1.2 m)";

    const cv::Mat mm = cv::imread((frames / (stem + "_depth_mm.png")).string(), cv::IMREAD_UNCHANGED);
    ASSERT_EQ(mm.type(), CV_16UC1) << stem << ": one 16-bit channel";
    EXPECT_EQ(mm.at<uint16_t>(0, 0), 0) << "no return is 0";
    EXPECT_EQ(mm.at<uint16_t>(3, 7), 1200) << "1.2 m";

    const cv::Mat mask = cv::imread((frames / (stem + "_mask.png")).string(), cv::IMREAD_UNCHANGED);
    ASSERT_EQ(mask.cols, kW);
    ASSERT_EQ(mask.rows, kH);
    for (int x = 0; x < kW; ++x)
      EXPECT_EQ(mask.at<cv::Vec3b>(2, x), x >= 4 ? cv::Vec3b(255, 255, 255) : cv::Vec3b(0, 0, 0)) << x;
  }
  EXPECT_FALSE(fs::exists(frames / "frame_00002_view9_rgb.png")) << "the invalid frame is not exported";
  const nlohmann::json transforms = nlohmann::json::parse(read_text(out_dir / "transforms.json"));
  ASSERT_EQ(transforms["frames"].size(), 3u) << "the invalid frame is not listed";
  EXPECT_EQ(transforms["frames"][2]["file_path"], "ag_camera_frames/frame_00003_view2_rgb.png");
  EXPECT_EQ(transforms["frames"][2]["message_index"], 3);

  const fs::path ply = out_dir / "ag_mapping_map" / "map_00000_v7.ply";
  const std::string text = read_text(ply);
  EXPECT_EQ(text.rfind("ply\nformat binary_little_endian 1.0\n", 0), 0u);
  EXPECT_NE(text.find("element vertex 2\n"), std::string::npos);
  EXPECT_NE(text.find("property float f_dc_0\n"), std::string::npos);
  EXPECT_NE(text.find("property float rot_3\nproperty float target_logit\nend_header\n"), std::string::npos);
  const splat::GaussianMap m = splat::read_3dgs_ply(ply.string());
  ASSERT_EQ(m.size(), 2);
  EXPECT_EQ(m.means(1, 2), -3.f);
  EXPECT_EQ(m.log_scales(1), -3.5f);
  EXPECT_EQ(m.opacity_logits(0), 1.5f);
  EXPECT_EQ(m.colors(0, 1), -0.25f);
  EXPECT_EQ(m.target_logits(1), -3.f);

  // --include limits the export to matching topics.
  const fs::path only_maps = dir / "only_maps";
  EXPECT_EQ(run_info("'" + rec.string() + "' --export '" + only_maps.string() + "' --include 'ag/mapping/*'", dir, &out), 0)
      << out;
  EXPECT_TRUE(fs::exists(only_maps / "ag_mapping_map" / "map_00000_v7.ply"));
  EXPECT_FALSE(fs::exists(only_maps / "ag_camera_frames"));
  EXPECT_FALSE(fs::exists(only_maps / "transforms.json")) << "no frame exported, no transforms.json";
}

// A frame that looks at `target` from `eye` (our optical camera: z forward, y down), with depth
// values to round (fractions of a mm), no return, and one beyond the 16-bit range.
msg::RgbdFrame posed_frame(uint32_t view_id, const Eigen::Vector3d& eye, const Eigen::Vector3d& target, double fx,
                           double cx) {
  msg::RgbdFrame f = make_frame(view_id);
  f.episode_id("ep-metric");
  f.intrinsics().fx(fx);
  f.intrinsics().fy(fx * 1.01);
  f.intrinsics().cx(cx);
  f.intrinsics().cy(2.75);
  f.intrinsics().far_m(100);
  const Eigen::Isometry3d T = geometry::look_at(eye, target);
  const Eigen::Quaterniond q(T.linear());
  f.camera_pose().position().x(eye.x());
  f.camera_pose().position().y(eye.y());
  f.camera_pose().position().z(eye.z());
  f.camera_pose().orientation().w(q.w());
  f.camera_pose().orientation().x(q.x());
  f.camera_pose().orientation().y(q.y());
  f.camera_pose().orientation().z(q.z());
  for (int i = 0; i < kW * kH; ++i) f.depth_m()[i] = 0.3f + 0.0123457f * static_cast<float>(i) + 0.0001f * view_id;
  f.depth_m()[5] = 0.f;   // no return
  f.depth_m()[6] = 70.f;  // beyond 65.535 m: clamped
  return f;
}

// The metric exports as another tool would load them: the 16-bit depth PNG with OpenCV
// (IMREAD_UNCHANGED) in mm against the recorded depth, and transforms.json with nlohmann json:
// the intrinsics against the recorded ones, each transform_matrix (nerfstudio: camera-to-world,
// OpenGL camera looking down -z) converted back to our optical world_T_camera against the
// recorded pose, and the files it names exist.
TEST(McapExport, MetricDepthAndNerfstudioTransformsReadBackLikeAnotherTool) {
  const fs::path dir = temp_dir("metric");
  const fs::path rec = dir / "metric.mcap";
  const Eigen::Vector3d target(0.5, 0.05, 0.02);
  std::vector<msg::RgbdFrame> frames = {posed_frame(0, {0.9, 0.3, 0.45}, target, 10, 4),
                                        posed_frame(1, {0.2, -0.35, 0.6}, target, 10, 4),
                                        posed_frame(2, {0.5, 0.4, 0.5}, target, 12, 4.25)};  // other intrinsics
  {
    mcap::Writer w(rec.string());
    const Recording ch = add_channels(w);
    uint64_t t = 1'700'000'000'000'000'000ull;
    for (uint32_t i = 0; i < frames.size(); ++i) {
      const auto bytes = dds::to_cdr<msg::RgbdFramePubSubType>(frames[i]);
      t += 1000;
      w.write(ch.frames, i, t, t, bytes.data(), bytes.size());
    }
    w.close();
  }
  const fs::path out_dir = dir / "out";
  std::string out;
  ASSERT_EQ(run_info("'" + rec.string() + "' --export '" + out_dir.string() + "'", dir, &out), 0) << out;

  const nlohmann::json doc = nlohmann::json::parse(read_text(out_dir / "transforms.json"));
  EXPECT_EQ(doc["camera_model"], "OPENCV");
  EXPECT_EQ(doc["fl_x"].get<double>(), 10.0);
  EXPECT_EQ(doc["fl_y"].get<double>(), 10.0 * 1.01);
  EXPECT_EQ(doc["cx"].get<double>(), 4.0) << "our pixel centres are at +0.5 like nerfstudio's: cx unchanged";
  EXPECT_EQ(doc["cy"].get<double>(), 2.75);
  EXPECT_EQ(doc["w"].get<int>(), kW);
  EXPECT_EQ(doc["h"].get<int>(), kH);
  for (const char* d : {"k1", "k2", "p1", "p2"}) EXPECT_EQ(doc[d].get<double>(), 0.0) << d;
  ASSERT_EQ(doc["frames"].size(), frames.size());

  for (size_t i = 0; i < frames.size(); ++i) {
    const msg::RgbdFrame& f = frames[i];
    const nlohmann::json& e = doc["frames"][i];
    SCOPED_TRACE("frame " + std::to_string(i));
    EXPECT_EQ(e["view_id"].get<uint32_t>(), f.view_id());
    EXPECT_EQ(e["episode_id"], "ep-metric");
    // Intrinsics of this frame: its own keys where they differ from the top level, else the top.
    auto intrinsic = [&](const char* key) { return (e.contains(key) ? e[key] : doc[key]).get<double>(); };
    EXPECT_EQ(intrinsic("fl_x"), f.intrinsics().fx());
    EXPECT_EQ(intrinsic("fl_y"), f.intrinsics().fy());
    EXPECT_EQ(intrinsic("cx"), f.intrinsics().cx());
    EXPECT_EQ(intrinsic("cy"), f.intrinsics().cy());
    EXPECT_EQ(intrinsic("w"), f.intrinsics().width());
    EXPECT_EQ(intrinsic("h"), f.intrinsics().height());
    EXPECT_EQ(e.contains("fl_x"), i == 2) << "only the frame with other intrinsics carries its own";

    // transform_matrix back to our convention: negate the OpenGL camera's y and z axes.
    const nlohmann::json& tm = e["transform_matrix"];
    ASSERT_EQ(tm.size(), 4u);
    Eigen::Matrix4d gl;
    for (int r = 0; r < 4; ++r) {
      ASSERT_EQ(tm[r].size(), 4u);
      for (int c = 0; c < 4; ++c) gl(r, c) = tm[r][c].get<double>();
    }
    EXPECT_EQ(gl.row(3), Eigen::RowVector4d(0, 0, 0, 1));
    const Eigen::Matrix4d ours = gl * Eigen::Vector4d(1, -1, -1, 1).asDiagonal();
    const Eigen::Quaterniond q(f.camera_pose().orientation().w(), f.camera_pose().orientation().x(),
                               f.camera_pose().orientation().y(), f.camera_pose().orientation().z());
    const Eigen::Vector3d eye(f.camera_pose().position().x(), f.camera_pose().position().y(), f.camera_pose().position().z());
    EXPECT_LT((ours.topLeftCorner<3, 3>() - q.normalized().toRotationMatrix()).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((ours.topRightCorner<3, 1>() - eye).norm(), 1e-12);
    // And what a nerfstudio user sees: the camera looks down its -z at the target, its +y is up.
    const Eigen::Vector3d look = -gl.block<3, 1>(0, 2);
    EXPECT_LT((look - (target - eye).normalized()).norm(), 1e-9);
    EXPECT_GT(gl(2, 1), 0.0) << "the OpenGL camera's y (image up) has a positive world z";

    ASSERT_TRUE(fs::exists(out_dir / e["file_path"].get<std::string>())) << e["file_path"];
    const cv::Mat mm = cv::imread((out_dir / e["depth_file_path"].get<std::string>()).string(), cv::IMREAD_UNCHANGED);
    ASSERT_FALSE(mm.empty()) << e["depth_file_path"];
    ASSERT_EQ(mm.type(), CV_16UC1);
    ASSERT_EQ(mm.cols, kW);
    ASSERT_EQ(mm.rows, kH);
    for (int y = 0; y < kH; ++y)
      for (int x = 0; x < kW; ++x) {
        const float d = f.depth_m()[y * kW + x];
        const uint16_t v = mm.at<uint16_t>(y, x);
        if (d == 0.f)
          EXPECT_EQ(v, 0) << "no depth stays 0 at " << x << "," << y;
        else if (d > 65.535f)
          EXPECT_EQ(v, 65535) << "clamped at " << x << "," << y;
        else
          EXPECT_LE(std::abs(v * 1e-3 - d), 1e-3) << "within 1 mm at " << x << "," << y << ": " << v << " mm vs " << d << " m";
      }
  }
}

TEST(McapInfo, SeveralFilesAreOneRecordingAndBadArgumentsAreReported) {
  const fs::path dir = temp_dir("info");
  for (int part = 0; part < 3; ++part) {
    mcap::Writer w((dir / ("run_000" + std::to_string(part) + ".mcap")).string());
    const Recording ch = add_channels(w);
    for (uint32_t i = 0; i < 10; ++i) {
      const uint8_t payload[16] = {};
      w.write(ch.other, 10 * part + i, 1'000'000'000ull * (part * 10 + i + 1), 0, payload, sizeof(payload));
    }
    w.close();
  }
  std::string out;
  ASSERT_EQ(run_info("'" + (dir / "run_0000.mcap").string() + "' '" + (dir / "run_0001.mcap").string() + "' '" +
                         (dir / "run_0002.mcap").string() + "'",
                     dir, &out),
            0)
      << out;
  EXPECT_NE(out.find("Duration:          29.000 s"), std::string::npos) << out;
  EXPECT_NE(out.find("Messages:          30"), std::string::npos) << out;
  EXPECT_NE(out.find("Count: 30 | Rate: 1.03 Hz | Size: 480 B"), std::string::npos) << out;
  EXPECT_NE(out.find("run_0002.mcap"), std::string::npos) << out;
  EXPECT_NE(out.find("all with summary"), std::string::npos) << out;

  ASSERT_EQ(run_info("--separate '" + dir.string() + "'", dir, &out), 0) << out;
  size_t summaries = 0;
  for (size_t p = out.find("Messages:          10"); p != std::string::npos; p = out.find("Messages:          10", p + 1))
    ++summaries;
  EXPECT_EQ(summaries, 3u) << out;

  EXPECT_EQ(run_info("", dir, &out), 2) << "no file";
  EXPECT_NE(out.find("files is required"), std::string::npos) << out;
  EXPECT_EQ(run_info("'" + (dir / "nope.mcap").string() + "'", dir, &out), 2);
  EXPECT_NE(out.find("no such file or directory"), std::string::npos) << out;
  const fs::path empty = temp_dir("empty");
  EXPECT_EQ(run_info("'" + empty.string() + "'", dir, &out), 2);
  EXPECT_NE(out.find("holds no .mcap file"), std::string::npos) << out;
  std::ofstream(dir / "not.mcap") << "hello";
  EXPECT_EQ(run_info("'" + (dir / "not.mcap").string() + "'", dir, &out), 1);
  EXPECT_NE(out.find("not.mcap"), std::string::npos) << out;
}

// Options that only mean something with --export are refused without it; the export folder is
// made (parents included) even when nothing is exported, or the run fails saying why.
TEST(McapInfo, ExportFiltersNeedExportAndTheExportFolderIsCreated) {
  const fs::path dir = temp_dir("needs");
  const fs::path rec = dir / "one.mcap";
  {
    mcap::Writer w(rec.string());
    const Recording ch = add_channels(w);
    const uint8_t payload[16] = {};
    w.write(ch.other, 0, 1'000'000'000ull, 0, payload, sizeof(payload));
    w.close();
  }
  std::string out;
  EXPECT_EQ(run_info("'" + rec.string() + "' --include 'ag/camera/*'", dir, &out), 2) << out;
  EXPECT_NE(out.find("--export"), std::string::npos) << "the message names the missing option:\n" << out;
  EXPECT_EQ(run_info("'" + rec.string() + "' --exclude 'ag/bench/*'", dir, &out), 2) << out;

  const fs::path nested = dir / "missing" / "deeper";
  ASSERT_EQ(run_info("'" + rec.string() + "' --export '" + nested.string() + "'", dir, &out), 0) << out;
  EXPECT_TRUE(fs::is_directory(nested)) << out;

  std::ofstream(dir / "a_file") << "x";
  EXPECT_EQ(run_info("'" + rec.string() + "' --export '" + (dir / "a_file").string() + "'", dir, &out), 1) << out;
  EXPECT_NE(out.find("cannot create the export folder"), std::string::npos) << out;
}

}  // namespace
}  // namespace agdds
