#include "settled_scene_cache.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "fnv1a.hpp"
#include "scene_settling.hpp"

namespace agdds::arm_sim {
namespace fs = std::filesystem;
namespace {

constexpr const char* kFormat = "agdds.settled_scene.v1";

std::string hex(std::uint64_t v) {
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(v));
  return text;
}

std::string entry_path(const std::string& dir, const Scene& scene, std::uint64_t key) {
  return (fs::path(dir) / (scene.kind + "-seed" + std::to_string(scene.seed) + "-" + hex(key) + ".json")).string();
}

template <class Matrix>
void mix_matrix(Fnv1a& f, const Matrix& m) {
  using Scalar = typename Matrix::Scalar;
  const Eigen::Matrix<Scalar, Matrix::RowsAtCompileTime, Matrix::ColsAtCompileTime> copy = m;
  f.mix(copy.data(), sizeof(Scalar) * static_cast<std::size_t>(copy.size()));
}

}  // namespace

std::uint64_t settle_key(const Scene& unsettled, const SceneOptions& o) {
  Fnv1a f;
  f.mix_string(kSettleVersion);
  f.mix_string(unsettled.kind);
  f.mix_value(unsettled.seed);
  for (const double v : {o.region_size_m, o.settle_with_box_s, o.settle_without_box_s, o.keep_radius_m}) f.mix_value(v);
  f.mix_value(o.object_count);
  const Table& t = unsettled.table;
  for (const double v : {t.top_z_m, t.min_xy_m.x(), t.min_xy_m.y(), t.max_xy_m.x(), t.max_xy_m.y(), t.thickness_m}) f.mix_value(v);
  mix_matrix(f, unsettled.workspace_centre_m);
  for (const SceneObject& obj : unsettled.objects) {
    const ObjectModel& m = obj.model;
    f.mix_value(obj.id);
    f.mix_value(static_cast<int>(m.family));
    for (const double v : {m.mass_kg, m.friction, m.bounding_radius_m, m.footprint_radius_m}) f.mix_value(v);
    mix_matrix(f, m.com_m);
    mix_matrix(f, m.inertia_com_kgm2);
    mix_matrix(f, m.bounds_centre_m);
    for (const auto& part : m.parts) {
      f.mix_value(part.vertices.size());
      for (const auto& v : part.vertices) mix_matrix(f, v);
      for (const auto& tri : part.triangles) mix_matrix(f, tri);
    }
    mix_matrix(f, obj.world_T_object.matrix());
  }
  return f.h;
}

bool load_settled_scene(const std::string& dir, std::uint64_t key, Scene& scene, SettleReport& report) {
  if (dir.empty()) return false;
  const std::string path = entry_path(dir, scene, key);
  std::ifstream in(path);
  if (!in) return false;
  auto ignore = [&](const std::string& why) {
    report.cache_problem = "ignored " + path + ": " + why;
    return false;
  };
  nlohmann::json j;
  try {
    in >> j;
    if (j.value("format", "") != kFormat) return ignore("not an " + std::string(kFormat) + " file");
    if (j.at("key") != hex(key) || j.at("kind") != scene.kind || j.at("seed").get<std::uint64_t>() != scene.seed)
      return ignore("its key, kind or seed is not this scene's");
    std::vector<SceneObject> settled;
    for (const auto& e : j.at("objects")) {
      const int id = e.at("id");
      const auto it = std::find_if(scene.objects.begin(), scene.objects.end(), [id](const SceneObject& o) { return o.id == id; });
      if (it == scene.objects.end()) return ignore("object " + std::to_string(id) + " is not in the scene");
      const std::vector<double> p = e.at("pose");
      if (p.size() != 12) return ignore("a pose needs 12 numbers (3x4, row-major)");
      Pose T = Pose::Identity();
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 4; ++c) {
          if (!std::isfinite(p[4 * r + c])) return ignore("a pose is not finite");
          T.matrix()(r, c) = p[4 * r + c];
        }
      if (!(T.linear().transpose() * T.linear()).isIdentity(1e-6)) return ignore("a pose's rotation is not orthonormal");
      SceneObject o = *it;
      o.world_T_object = T;
      settled.push_back(std::move(o));
    }
    Scene candidate = scene;
    candidate.objects = std::move(settled);
    candidate.target_id = j.at("target_id");
    if (!candidate.objects.empty()) (void)candidate.object(candidate.target_id);
    if (j.at("pose_hash") != hex(candidate.pose_hash())) return ignore("its poses do not match its pose_hash");
    report.simulated_s = j.at("simulated_s");
    report.removed_objects = j.at("removed_objects");
    report.from_cache = true;
    scene = std::move(candidate);
    return true;
  } catch (const std::exception& e) {
    return ignore(e.what());
  }
}

void store_settled_scene(const std::string& dir, std::uint64_t key, const Scene& scene, SettleReport& report) {
  if (dir.empty()) return;
  nlohmann::json objects = nlohmann::json::array();
  for (const SceneObject& o : scene.objects) {
    std::vector<double> p;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) p.push_back(o.world_T_object.matrix()(r, c));
    objects.push_back({{"id", o.id}, {"family", static_cast<int>(o.model.family)}, {"pose", p}});
  }
  const nlohmann::json j{{"format", kFormat},
                         {"settle_version", kSettleVersion},
                         {"key", hex(key)},
                         {"kind", scene.kind},
                         {"seed", scene.seed},
                         {"simulated_s", report.simulated_s},
                         {"cpu_s", report.cpu_s},
                         {"removed_objects", report.removed_objects},
                         {"target_id", scene.target_id},
                         {"pose_hash", hex(scene.pose_hash())},
                         {"objects", objects}};
  const std::string path = entry_path(dir, scene, key);
  // Written beside, then renamed: processes settling the same seed at once each write a whole file.
  const std::string tmp = path + ".tmp" + std::to_string(getpid());
  std::error_code ec;
  fs::create_directories(dir, ec);
  {
    std::ofstream out(tmp);
    if (out) out << j.dump() << "\n";
    if (!out) {
      report.cache_problem = "cannot write " + tmp + (ec ? ": " + ec.message() : std::string());
      fs::remove(tmp, ec);
      return;
    }
  }
  fs::rename(tmp, path, ec);
  if (ec) {
    report.cache_problem = "cannot rename " + tmp + " to " + path + ": " + ec.message();
    fs::remove(tmp, ec);
  }
}

std::string default_scene_cache_dir() {
  if (const char* v = std::getenv("AGDDS_SCENE_CACHE")) {
    const std::string s = v;
    return s == "off" ? std::string() : s;
  }
  if (const char* x = std::getenv("XDG_CACHE_HOME"); x && *x) return (fs::path(x) / "agdds" / "scenes").string();
  if (const char* h = std::getenv("HOME"); h && *h) return (fs::path(h) / ".cache" / "agdds" / "scenes").string();
  return "";
}

}  // namespace agdds::arm_sim
