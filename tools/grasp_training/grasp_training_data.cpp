#include "grasp_training_data.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <random>
#include <stdexcept>

#include <Eigen/Geometry>

#include "agdds/grasp/se3_noise.hpp"
#include "agdds/inference/grasp_inference.hpp"
#include "grasp_dataset_io.hpp"

namespace agdds::grasp_training {

using nlohmann::json;

const char* to_string(Split split) {
  switch (split) {
    case Split::kTrain: return "train";
    case Split::kValidation: return "validation";
    case Split::kTest: return "test";
  }
  return "?";
}

namespace {

Split split_from_string(const std::string& s) {
  if (s == "train") return Split::kTrain;
  if (s == "validation") return Split::kValidation;
  if (s == "test") return Split::kTest;
  throw std::runtime_error("unknown split \"" + s + "\"");
}

void fnv1a(std::uint64_t& h, const std::string& bytes) {
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
}

}  // namespace

std::vector<TrainingItem> TrainingData::items(Split split) const {
  std::vector<TrainingItem> out;
  for (int s = 0; s < static_cast<int>(scenes.size()); ++s) {
    const TrainingScene& scene = scenes[s];
    if (scene.split != split) continue;
    for (int m = 0; m < static_cast<int>(scene.maps.size()); ++m)
      for (int g = 0; g < static_cast<int>(scene.world_T_tcp.size()); ++g) out.push_back({s, m, g});
  }
  return out;
}

int TrainingData::grasp_count(Split split) const {
  int n = 0;
  for (const auto& s : scenes)
    if (s.split == split) n += static_cast<int>(s.world_T_tcp.size());
  return n;
}

int TrainingData::success_count(Split split) const {
  int n = 0;
  for (const auto& s : scenes)
    if (s.split == split) n += static_cast<int>(std::count(s.success.begin(), s.success.end(), 1));
  return n;
}

int TrainingData::scene_count(Split split) const {
  return static_cast<int>(std::count_if(scenes.begin(), scenes.end(), [&](const TrainingScene& s) { return s.split == split; }));
}

double yaw_rad(int k, int count) { return 2.0 * 3.14159265358979323846 * k / count; }

bool scene_from_record(const json& record, const TrainingDataSettings& settings, const inference::GraspEnergyModel& model,
                       TrainingScene* out, int* skipped_maps) {
  TrainingScene scene;
  scene.seed = record.at("seed").get<std::uint64_t>();
  scene.split = split_from_string(record.at("split").get<std::string>());
  scene.kind = record.value("kind", "");
  for (const json& g : record.at("grasps")) {
    const std::string outcome = g.at("outcome").get<std::string>();
    if (outcome != "success" && outcome != "drop" && outcome != "fail")
      throw std::runtime_error("seed " + std::to_string(scene.seed) + ": unknown outcome \"" + outcome + "\"");
    scene.world_T_tcp.push_back(grasp_dataset::pose_from_json(g.at("world_T_tcp")));
    scene.success.push_back(outcome == "success" ? 1 : 0);
  }
  for (const json& m : record.at("maps")) {
    Expected<inference::MapPointSet> set = grasp_dataset::scene_points_from_stored_map(
        grasp_dataset::decode_map_points(m.at("points")), settings.map_points, settings.probability_clamp);
    if (!set) {
      if (skipped_maps) ++*skipped_maps;
      continue;
    }
    TrainingMap tm;
    tm.view_count = m.value("views", 0);
    tm.points = std::move(set->points);
    tm.index = std::make_shared<const inference::ScenePointIndex>(model.make_index(tm.points));
    tm.yaw_indices.push_back(tm.index);
    for (int k = 1; k < std::max(1, settings.yaw_copies); ++k) {
      const Eigen::Matrix3d r = Eigen::AngleAxisd(yaw_rad(k, settings.yaw_copies), Eigen::Vector3d::UnitZ()).toRotationMatrix();
      inference::ScenePoints turned = tm.points;
      turned.target = r * tm.points.target;
      turned.background = r * tm.points.background;
      tm.yaw_indices.push_back(std::make_shared<const inference::ScenePointIndex>(model.make_index(turned)));
    }
    scene.maps.push_back(std::move(tm));
  }
  if (scene.maps.empty() || scene.world_T_tcp.empty()) return false;
  *out = std::move(scene);
  return true;
}

Eigen::Matrix3Xd scene_target_points_world(const TrainingScene& scene) {
  Eigen::Index n = 0;
  for (const TrainingMap& m : scene.maps) n += m.points.target.cols();
  Eigen::Matrix3Xd out(3, n);
  Eigen::Index at = 0;
  for (const TrainingMap& m : scene.maps) {
    out.middleCols(at, m.points.target.cols()) = m.points.target.colwise() + m.points.centre_world;
    at += m.points.target.cols();
  }
  return out;
}

int add_empty_grasp_negatives(TrainingScene& scene, const Eigen::Matrix3Xd& target, int count, double margin_m) {
  if (count <= 0 || scene.world_T_tcp.empty() || scene.maps.empty()) return 0;
  std::mt19937_64 rng(grasp::sample_stream_seed(scene.seed, 0xE6E6));
  std::uniform_int_distribution<std::size_t> pick(0, scene.world_T_tcp.size() - 1);
  std::uniform_real_distribution<double> distance(0.02, 0.08);
  std::normal_distribution<double> normal;
  int added = 0;
  for (int k = 0; k < count; ++k) {
    for (int draw = 0; draw < 20; ++draw) {
      Pose g = scene.world_T_tcp[pick(rng)];
      Eigen::Vector3d direction(normal(rng), normal(rng), normal(rng));
      if (direction.norm() < 1e-9) continue;
      g.translation() += distance(rng) * direction.normalized();
      const Eigen::Vector3d turn = 0.15 * Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
      g.linear() = (g.linear() * Eigen::AngleAxisd(turn.norm(), turn.norm() > 0 ? turn.normalized() : Eigen::Vector3d::UnitZ()))
                       .eval();
      if (inference::finger_sweep_holds_any(target, g, margin_m)) continue;
      scene.world_T_tcp.push_back(g);
      scene.success.push_back(0);
      ++added;
      break;
    }
  }
  return added;
}

TrainingData load_training_data(const std::vector<std::string>& shard_paths, const TrainingDataSettings& settings,
                                const inference::GraspEnergyModel& model) {
  std::map<std::uint64_t, json> by_seed;  // first record of each seed wins
  std::vector<json> sampled;
  TrainingData data;
  for (const std::string& path : shard_paths) {
    for (json& record : grasp_dataset::read_shard(path)) {
      const std::string type = record.value("type", "");
      if (type == "sampled") sampled.push_back(std::move(record));
      if (type != "scene") continue;
      if (record.contains("error")) {
        ++data.skipped_error_records;
        continue;
      }
      const std::uint64_t seed = record.at("seed").get<std::uint64_t>();
      // The benchmark and the evaluations rely on these seeds being piles no model has seen.
      if (seed >= grasp_dataset::kFirstHeldOutSeed)
        throw std::runtime_error(path + ": scene seed " + std::to_string(seed) + " is in the held-out range (>= " +
                                 std::to_string(grasp_dataset::kFirstHeldOutSeed) +
                                 ", docs/grasp_dataset.md): it must never be trained on; take it out of the shards");
      if (!settings.seed_ranges.empty() &&
          std::none_of(settings.seed_ranges.begin(), settings.seed_ranges.end(),
                       [&](const auto& r) { return seed >= r.first && seed <= r.second; }))
        continue;
      by_seed.emplace(seed, std::move(record));
    }
  }
  for (json& extra : sampled) {  // in file order, so the merged records do not depend on anything else
    const auto it = by_seed.find(extra.at("seed").get<std::uint64_t>());
    if (it == by_seed.end() || it->second.value("pose_hash", "") != extra.value("pose_hash", "")) {
      ++data.skipped_sampled_records;
      continue;
    }
    for (json& g : extra.at("grasps")) it->second.at("grasps").push_back(std::move(g)), ++data.sampled_grasps;
  }
  std::uint64_t hash = 1469598103934665603ull;
  for (const auto& [seed, record] : by_seed) {
    TrainingScene scene;
    if (!scene_from_record(record, settings, model, &scene, &data.skipped_maps)) {
      ++data.skipped_scenes;
      continue;
    }
    fnv1a(hash, record.dump());
    const Eigen::Matrix3Xd target = scene_target_points_world(scene);
    for (std::size_t g = 0; g < scene.world_T_tcp.size(); ++g)
      if (!inference::finger_sweep_holds_any(target, scene.world_T_tcp[g], 0.0))
        ++data.empty_labels, data.empty_label_successes += scene.success[g];
    data.empty_grasp_negatives += add_empty_grasp_negatives(scene, target, settings.empty_grasp_negatives, settings.empty_grasp_margin_m);
    data.seeds.push_back(seed);
    data.scenes.push_back(std::move(scene));
  }
  if (settings.empty_grasp_negatives > 0)  // other labels, so another training set
    fnv1a(hash, "empty_grasp_negatives " + std::to_string(settings.empty_grasp_negatives) + " margin " +
                    std::to_string(settings.empty_grasp_margin_m));
  char text[32];
  std::snprintf(text, sizeof text, "fnv1a64:%016llx", static_cast<unsigned long long>(hash));
  data.hash = text;
  return data;
}

std::vector<std::pair<std::uint64_t, std::uint64_t>> parse_seed_ranges(const std::string& text) {
  std::vector<std::pair<std::uint64_t, std::uint64_t>> out;
  std::size_t begin = 0;
  while (begin < text.size()) {
    std::size_t end = text.find(',', begin);
    if (end == std::string::npos) end = text.size();
    const std::string part = text.substr(begin, end - begin);
    const std::size_t dash = part.find('-');
    try {
      std::size_t used = 0;
      if (dash == std::string::npos) {
        const std::uint64_t v = std::stoull(part, &used);
        if (used != part.size()) throw std::invalid_argument("");
        out.emplace_back(v, v);
      } else {
        const std::string a = part.substr(0, dash), b = part.substr(dash + 1);
        std::size_t ua = 0, ub = 0;
        const std::uint64_t lo = std::stoull(a, &ua), hi = std::stoull(b, &ub);
        if (ua != a.size() || ub != b.size() || lo > hi) throw std::invalid_argument("");
        out.emplace_back(lo, hi);
      }
    } catch (const std::exception&) {
      throw std::invalid_argument("seed ranges: bad part \"" + part + "\" (expected a, a-b, comma separated)");
    }
    begin = end + 1;
  }
  return out;
}

std::string format_seed_ranges(const std::vector<std::uint64_t>& seeds) {
  std::string out;
  for (std::size_t i = 0; i < seeds.size();) {
    std::size_t j = i;
    while (j + 1 < seeds.size() && seeds[j + 1] == seeds[j] + 1) ++j;
    if (!out.empty()) out += ",";
    out += std::to_string(seeds[i]);
    if (j > i) out += "-" + std::to_string(seeds[j]);
    i = j + 1;
  }
  return out;
}

std::vector<std::string> list_shards(const std::string& directory) {
  std::vector<std::string> out;
  for (const auto& entry : std::filesystem::directory_iterator(directory)) {
    const std::string name = entry.path().filename().string();
    if (entry.is_regular_file() && (name.rfind("shard_", 0) == 0 || name.rfind("sampled_", 0) == 0) && name.size() > 4 &&
        name.substr(name.size() - 4) == ".zst")
      out.push_back(entry.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace agdds::grasp_training
