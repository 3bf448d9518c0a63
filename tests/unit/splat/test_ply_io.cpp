// 3DGS .ply export (common/splat ply_io): the header a splat viewer expects, the raw bytes of a
// vertex, a bitwise round trip, and clear errors for files it cannot read.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "agdds/splat/ply_io.hpp"

namespace agdds::splat {
namespace {

namespace fs = std::filesystem;

std::string temp_path(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("agdds_ply_io_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return (dir / name).string();
}

std::string read_all(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

GaussianMap sample_map() {
  GaussianMap m;
  m.resize(3);
  for (int i = 0; i < 3; ++i) {
    for (int k = 0; k < 3; ++k) {
      m.means(i, k) = 0.1f * static_cast<float>(i) + 0.01f * static_cast<float>(k) - 0.3f;
      m.colors(i, k) = -1.5f + 0.7f * static_cast<float>(i + k);
    }
    m.log_scales(i) = -4.f + 0.25f * static_cast<float>(i);
    m.opacity_logits(i) = 2.f - static_cast<float>(i);
    m.target_logits(i) = -3.f + 2.5f * static_cast<float>(i);
  }
  return m;
}

constexpr const char* kExpectedHeader =
    "ply\nformat binary_little_endian 1.0\ncomment agdds 3DGS map: isotropic Gaussians, SH degree 0\n"
    "element vertex 3\nproperty float x\nproperty float y\nproperty float z\nproperty float nx\n"
    "property float ny\nproperty float nz\nproperty float f_dc_0\nproperty float f_dc_1\nproperty float f_dc_2\n"
    "property float opacity\nproperty float scale_0\nproperty float scale_1\nproperty float scale_2\n"
    "property float rot_0\nproperty float rot_1\nproperty float rot_2\nproperty float rot_3\n"
    "property float target_logit\nend_header\n";

float float_at(const std::string& bytes, size_t offset) {
  float f;
  std::memcpy(&f, bytes.data() + offset, 4);  // the test host is little endian, like the file
  return f;
}

TEST(PlyIo, HeaderAndVertexBytesFollowThe3dgsLayout) {
  const GaussianMap m = sample_map();
  const std::string path = temp_path("layout.ply");
  write_3dgs_ply(path, m);
  const std::string bytes = read_all(path);
  const std::string header = kExpectedHeader;
  ASSERT_EQ(bytes.substr(0, header.size()), header);
  ASSERT_EQ(bytes.size(), header.size() + 3 * 18 * 4);
  const size_t v1 = header.size() + 18 * 4;  // the second vertex
  EXPECT_EQ(float_at(bytes, v1 + 0), m.means(1, 0));
  EXPECT_EQ(float_at(bytes, v1 + 8), m.means(1, 2));
  for (int k = 3; k < 6; ++k) EXPECT_EQ(float_at(bytes, v1 + 4 * k), 0.f) << "normal " << k;
  EXPECT_EQ(float_at(bytes, v1 + 24), m.colors(1, 0));
  EXPECT_EQ(float_at(bytes, v1 + 32), m.colors(1, 2));
  EXPECT_EQ(float_at(bytes, v1 + 36), m.opacity_logits(1));
  for (int k = 10; k < 13; ++k) EXPECT_EQ(float_at(bytes, v1 + 4 * k), m.log_scales(1)) << "scale " << k - 10;
  EXPECT_EQ(float_at(bytes, v1 + 52), 1.f) << "rot_0 = w of the identity";
  for (int k = 14; k < 17; ++k) EXPECT_EQ(float_at(bytes, v1 + 4 * k), 0.f);
  EXPECT_EQ(float_at(bytes, v1 + 68), m.target_logits(1));
}

TEST(PlyIo, RoundTripIsBitwise) {
  const GaussianMap m = sample_map();
  const std::string path = temp_path("round_trip.ply");
  write_3dgs_ply(path, m);
  const GaussianMap r = read_3dgs_ply(path);
  ASSERT_EQ(r.size(), 3);
  EXPECT_EQ(r.means, m.means);
  EXPECT_EQ(r.colors, m.colors);
  EXPECT_EQ(r.log_scales, m.log_scales);
  EXPECT_EQ(r.opacity_logits, m.opacity_logits);
  EXPECT_EQ(r.target_logits, m.target_logits);

  write_3dgs_ply(path, m, {/*target_logit=*/false});
  EXPECT_EQ(read_all(path).find("target_logit"), std::string::npos);
  const GaussianMap without = read_3dgs_ply(path);
  EXPECT_EQ(without.means, m.means);
  EXPECT_TRUE((without.target_logits.array() == 0.f).all()) << "a missing target_logit reads as 0";

  GaussianMap empty;
  empty.resize(0);
  write_3dgs_ply(path, empty);
  EXPECT_EQ(read_3dgs_ply(path).size(), 0);
}

// Another tool's file: extra SH bands, properties in another order, an anisotropic scale.
TEST(PlyIo, ReadsOtherPropertyOrdersAndSkipsUnknownProperties) {
  const std::string path = temp_path("foreign.ply");
  std::string text =
      "ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty float f_dc_0\nproperty float f_dc_1\n"
      "property float f_dc_2\nproperty uchar flag\nproperty float f_rest_0\nproperty float opacity\nproperty float x\n"
      "property float y\nproperty float z\nproperty float scale_0\nproperty float scale_1\nproperty float scale_2\n"
      "end_header\n";
  const float before[3] = {0.5f, -0.5f, 1.f};
  const float after[8] = {9.f, 3.f, 1.f, 2.f, 3.f, -1.f, -2.f, -3.f};
  text.append(reinterpret_cast<const char*>(before), 12);
  text.push_back('\x07');
  text.append(reinterpret_cast<const char*>(after), 32);
  std::ofstream(path, std::ios::binary) << text;
  const GaussianMap m = read_3dgs_ply(path);
  ASSERT_EQ(m.size(), 1);
  EXPECT_EQ(m.colors(0, 1), -0.5f);
  EXPECT_EQ(m.opacity_logits(0), 3.f);
  EXPECT_EQ(m.means(0, 2), 3.f);
  EXPECT_FLOAT_EQ(m.log_scales(0), -2.f) << "mean of the three log scales";
}

void expect_read_error(const std::string& name, const std::string& content, const std::string& reason) {
  const std::string path = temp_path(name);
  std::ofstream(path, std::ios::binary) << content;
  try {
    read_3dgs_ply(path);
    ADD_FAILURE() << name << ": no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(reason), std::string::npos) << name << ": " << e.what();
  }
}

TEST(PlyIo, BadFilesGiveTheReason) {
  expect_read_error("not_ply.ply", "hello\n", "not a PLY file");
  expect_read_error("ascii.ply", "ply\nformat ascii 1.0\nelement vertex 0\nend_header\n", "format 'ascii'");
  expect_read_error("no_end.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 1\n", "before end_header");
  expect_read_error("missing.ply",
                    "ply\nformat binary_little_endian 1.0\nelement vertex 0\nproperty float x\nend_header\n",
                    "missing vertex property 'y'");
  const GaussianMap m = sample_map();
  const std::string good = temp_path("good.ply");
  write_3dgs_ply(good, m);
  const std::string bytes = read_all(good);
  expect_read_error("truncated.ply", bytes.substr(0, bytes.size() - 5), "expected 216");
  std::string nan_bytes = bytes;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(&nan_bytes[std::string(kExpectedHeader).size()], &nan, 4);
  expect_read_error("nan.ply", nan_bytes, "finite");
  EXPECT_THROW(read_3dgs_ply(temp_path("does_not_exist.ply")), std::runtime_error);

  GaussianMap bad = sample_map();
  bad.log_scales(2) = std::numeric_limits<float>::infinity();
  EXPECT_THROW(write_3dgs_ply(temp_path("bad.ply"), bad), std::invalid_argument);
}

}  // namespace
}  // namespace agdds::splat
