#include "grasp_dataset_io.hpp"

#include <zstd.h>

#include <algorithm>
#include <random>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <stdexcept>

#include "agdds/base64/base64.hpp"

namespace agdds::grasp_dataset {

using nlohmann::json;

SceneChoice scene_choice(std::uint64_t seed) {
  std::mt19937 rng(static_cast<std::uint32_t>(seed * 2654435761u + 12345u));
  const double u = std::uniform_real_distribution<double>(0, 1)(rng);
  if (u < 0.7) return {"pile", std::uniform_int_distribution<int>(4, 10)(rng)};
  if (u < 0.9) return {"packed", std::uniform_int_distribution<int>(4, 8)(rng)};
  return {"single", 1};
}

const char* split_of(std::uint64_t seed) { return seed % 10 == 9 ? "test" : seed % 10 == 8 ? "validation" : "train"; }

std::vector<std::string> shard_files(const std::vector<std::string>& paths) {
  std::vector<std::string> files;
  for (const std::string& p : paths) {
    if (std::filesystem::is_directory(p)) {
      std::vector<std::string> in_dir;
      for (const auto& e : std::filesystem::directory_iterator(p))
        if (e.path().extension() == ".zst") in_dir.push_back(e.path().string());
      std::sort(in_dir.begin(), in_dir.end());
      files.insert(files.end(), in_dir.begin(), in_dir.end());
    } else if (std::filesystem::exists(p)) {
      files.push_back(p);
    } else {
      throw std::runtime_error("no shard file or folder " + p);
    }
  }
  return files;
}

std::vector<json> read_shard(const std::string& path, bool repair) {
  std::string bytes;
  {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw std::runtime_error("cannot open " + path);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  std::vector<json> records;
  std::size_t pos = 0;
  while (pos < bytes.size()) {
    const char* frame = bytes.data() + pos;
    const std::size_t left = bytes.size() - pos;
    const std::size_t frame_size = ZSTD_findFrameCompressedSize(frame, left);
    const unsigned long long content = ZSTD_isError(frame_size) ? ZSTD_CONTENTSIZE_ERROR : ZSTD_getFrameContentSize(frame, left);
    std::string text;
    bool ok = !ZSTD_isError(frame_size) && content != ZSTD_CONTENTSIZE_ERROR && content != ZSTD_CONTENTSIZE_UNKNOWN;
    if (ok) {
      text.resize(content);
      const std::size_t n = ZSTD_decompress(text.data(), text.size(), frame, frame_size);
      ok = !ZSTD_isError(n) && n == content;
    }
    json j;
    if (ok) {
      try {
        j = json::parse(text);
      } catch (const json::exception&) {
        ok = false;
      }
    }
    if (!ok) {
      // Only the last frame may be broken (the writer died while appending it).
      const bool is_last = ZSTD_isError(frame_size) || pos + frame_size >= bytes.size();
      if (!is_last) throw std::runtime_error(path + ": corrupt record " + std::to_string(records.size() + 1));
      if (repair) std::filesystem::resize_file(path, pos);
      break;
    }
    records.push_back(std::move(j));
    pos += frame_size;
  }
  return records;
}

void append_record(const std::string& path, const json& record) {
  const std::string text = record.dump();
  std::string out(ZSTD_compressBound(text.size()), '\0');
  const std::size_t n = ZSTD_compress(out.data(), out.size(), text.data(), text.size(), 9);
  if (ZSTD_isError(n)) throw std::runtime_error(std::string("zstd: ") + ZSTD_getErrorName(n));
  std::ofstream f(path, std::ios::binary | std::ios::app);
  f.write(out.data(), static_cast<std::streamsize>(n));
  f.flush();
  if (!f) throw std::runtime_error("cannot append to " + path);
}

MapPoints select_map_points(const splat::GaussianMap& map, const Eigen::Vector3d& origin_world, double radius_m,
                            double min_opacity) {
  MapPoints p;
  p.origin_world = origin_world;
  std::vector<int> keep;
  const Eigen::Vector3f o = origin_world.cast<float>();
  for (int i = 0; i < map.size(); ++i) {
    const float opacity = 1.0f / (1.0f + std::exp(-map.opacity_logits(i)));
    if (opacity <= min_opacity) continue;
    if ((map.means.row(i).transpose() - o).norm() > radius_m) continue;
    keep.push_back(i);
  }
  p.offsets_m.resize(3, static_cast<int>(keep.size()));
  for (std::size_t k = 0; k < keep.size(); ++k) {
    const int i = keep[k];
    p.offsets_m.col(static_cast<int>(k)) = map.means.row(i).transpose() - o;
    p.target_prob.push_back(1.0f / (1.0f + std::exp(-map.target_logits(i))));
    p.opacity.push_back(1.0f / (1.0f + std::exp(-map.opacity_logits(i))));
  }
  return p;
}

namespace {
constexpr double kPositionQuantumM = 1e-4;

std::uint8_t to_u8(float v) { return static_cast<std::uint8_t>(std::lround(std::min(1.0f, std::max(0.0f, v)) * 255.0f)); }
}  // namespace

json encode_map_points(const MapPoints& p) {
  const int n = static_cast<int>(p.offsets_m.cols());
  std::vector<std::uint8_t> xyz(6 * static_cast<std::size_t>(n)), target(n), opacity(n);
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) {
      const long q = std::lround(p.offsets_m(k, i) / kPositionQuantumM);
      if (q < -32768 || q > 32767) throw std::invalid_argument("map point farther than 3.27 m from the origin");
      const auto v = static_cast<std::uint16_t>(static_cast<std::int16_t>(q));
      xyz[6 * i + 2 * k] = static_cast<std::uint8_t>(v & 0xff);  // little endian
      xyz[6 * i + 2 * k + 1] = static_cast<std::uint8_t>(v >> 8);
    }
    target[i] = to_u8(p.target_prob[i]);
    opacity[i] = to_u8(p.opacity[i]);
  }
  return {{"origin", {p.origin_world.x(), p.origin_world.y(), p.origin_world.z()}},
          {"count", n},
          {"position_quantum_m", kPositionQuantumM},
          {"xyz_int16_base64", base64::encode(xyz.data(), xyz.size())},
          {"target_u8_base64", base64::encode(target.data(), target.size())},
          {"opacity_u8_base64", base64::encode(opacity.data(), opacity.size())}};
}

MapPoints decode_map_points(const json& j) {
  MapPoints p;
  const auto o = j.at("origin");
  p.origin_world = Eigen::Vector3d(o.at(0).get<double>(), o.at(1).get<double>(), o.at(2).get<double>());
  const int n = j.at("count").get<int>();
  const double quantum = j.at("position_quantum_m").get<double>();
  const auto xyz = base64::decode(j.at("xyz_int16_base64").get<std::string>());
  const auto target = base64::decode(j.at("target_u8_base64").get<std::string>());
  const auto opacity = base64::decode(j.at("opacity_u8_base64").get<std::string>());
  if (n < 0 || xyz.size() != 6 * static_cast<std::size_t>(n) || target.size() != static_cast<std::size_t>(n) ||
      opacity.size() != static_cast<std::size_t>(n))
    throw std::runtime_error("map points: sizes do not match count " + std::to_string(n));
  p.offsets_m.resize(3, n);
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) {
      const auto v = static_cast<std::int16_t>(static_cast<std::uint16_t>(xyz[6 * i + 2 * k] | (xyz[6 * i + 2 * k + 1] << 8)));
      p.offsets_m(k, i) = static_cast<float>(v * quantum);
    }
    p.target_prob.push_back(target[i] / 255.0f);
    p.opacity.push_back(opacity[i] / 255.0f);
  }
  return p;
}

json pose_json(const geometry::Pose& T) {
  const Eigen::Quaterniond q(T.linear());
  const Eigen::Vector3d p = T.translation();
  return json::array({p.x(), p.y(), p.z(), q.w(), q.x(), q.y(), q.z()});
}

geometry::Pose pose_from_json(const json& j) {
  Eigen::Quaterniond q(j.at(3).get<double>(), j.at(4).get<double>(), j.at(5).get<double>(), j.at(6).get<double>());
  q.normalize();
  return geometry::make_pose(Eigen::Vector3d(j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>()), q);
}

splat::GaussianMap gaussian_map_from_stored_map(const MapPoints& stored, double probability_clamp) {
  auto logit = [probability_clamp](double p) {
    p = std::clamp(p, probability_clamp, 1.0 - probability_clamp);
    return static_cast<float>(std::log(p / (1.0 - p)));
  };
  const int n = static_cast<int>(stored.offsets_m.cols());
  splat::GaussianMap map;
  map.set_zero(n);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d mean = stored.origin_world + stored.offsets_m.col(i).cast<double>();
    map.means.row(i) = mean.cast<float>().transpose();
    map.log_scales(i) = static_cast<float>(std::log(0.002));
    map.opacity_logits(i) = logit(stored.opacity[i]);
    map.target_logits(i) = logit(stored.target_prob[i]);
  }
  return map;
}

Expected<inference::MapPointSet> scene_points_from_stored_map(const MapPoints& stored,
                                                              const inference::MapPointSettings& settings,
                                                              double probability_clamp) {
  return inference::extract_map_points(gaussian_map_from_stored_map(stored, probability_clamp), settings);
}

}  // namespace agdds::grasp_dataset
