#pragma once
// Recordings written with our MCAP writer as agdds_record would write them (CDR payloads of the
// generated types, type_name metadata), and agdds_mcap_info run as a process on them: shared by
// the export tests.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "agdds/dds/cdr.hpp"  // dds::to_cdr: a message as its recorded bytes
#include "agdds/mcap/writer.hpp"
#include "agdds/msg/cameraPubSubTypes.h"
#include "agdds/msg/mapPubSubTypes.h"

namespace agdds::testing_recordings {

namespace fs = std::filesystem;


constexpr int kW = 8, kH = 6;

inline fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("agdds_mcap_export_" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

inline std::string read_text(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

inline msg::RgbdFrame make_frame(uint32_t view_id) {
  msg::RgbdFrame f;
  f.view_id(view_id);
  f.intrinsics().width(kW);
  f.intrinsics().height(kH);
  f.intrinsics().fx(10);
  f.intrinsics().fy(10);
  f.intrinsics().cx(4);
  f.intrinsics().cy(3);
  f.intrinsics().near_m(0.1);
  f.intrinsics().far_m(5);
  f.camera_pose().orientation().w(1);
  f.rgb().resize(kW * kH * 3);
  f.depth_m().resize(kW * kH);
  f.target_mask().resize(kW * kH);
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const int i = y * kW + x;
      f.rgb()[3 * i + 0] = static_cast<uint8_t>(30 * x);
      f.rgb()[3 * i + 1] = static_cast<uint8_t>(40 * y);
      f.rgb()[3 * i + 2] = static_cast<uint8_t>(100 + view_id);
      f.depth_m()[i] = 0.5f + 0.1f * static_cast<float>(x);
      f.target_mask()[i] = x >= 4 ? 1 : 0;
    }
  f.depth_m()[0] = 0.f;  // no return
  return f;
}

inline msg::GaussianMap make_map() {
  msg::GaussianMap m;
  m.map_version(7);
  m.num_gaussians(2);
  m.means({0.1f, 0.2f, 0.3f, -1.f, -2.f, -3.f});
  m.log_scales({-4.f, -3.5f});
  m.opacity_logits({1.5f, -0.5f});
  m.colors({0.25f, -0.25f, 1.f, 2.f, 0.f, -1.f});
  m.target_logits({3.f, -3.f});
  return m;
}

struct Recording {
  uint16_t frames, map, other;
};

// A file of our writer with the channels agdds_record would write for these types.
inline Recording add_channels(mcap::Writer& w) {
  const uint16_t cam = w.add_schema("agdds::msg::RgbdFrame", "omgidl", {'x'});
  const uint16_t map = w.add_schema("agdds::msg::GaussianMap", "omgidl", {'x'});
  const uint16_t ping = w.add_schema("agdds::msg::BenchSample", "omgidl", {'x'});
  return {w.add_channel(cam, "ag/camera/frames", "cdr", {{"type_name", "agdds::msg::RgbdFrame"}, {"qos_class", "large"}}),
          w.add_channel(map, "ag/mapping/map", "cdr", {{"type_name", "agdds::msg::GaussianMap"}, {"qos_class", "state"}}),
          w.add_channel(ping, "ag/bench/ping", "cdr", {{"type_name", "agdds::msg::BenchSample"}, {"qos_class", "large"}})};
}

inline int run_info(const std::string& args, const fs::path& dir, std::string* out) {
  const std::string cmd = std::string(AGDDS_BIN_AGDDS_MCAP_INFO) + " " + args + " > '" + (dir / "out.txt").string() +
                          "' 2> '" + (dir / "err.txt").string() + "'";
  const int rc = std::system(cmd.c_str());
  *out = read_text(dir / "out.txt") + read_text(dir / "err.txt");
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

}  // namespace agdds::testing_recordings
