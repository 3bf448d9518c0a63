// agdds_grasp_dataset: the training data of the grasp model (docs/grasp_dataset.md). For each scene
// seed of a range: a seeded arm_sim scene (pile of 4-10 objects, packed, or a single object, chosen
// by the seed), five views taken by the simulated arm (the episode's two fixed views, then three
// reachable views from the candidate-view distribution), the 3DGS map fitted by the mapping library
// after views 2, 3, 4 and 5 exactly as the mapping service does, and grasp candidates around the
// target (antipodal, perturbed antipodal, random near the target), each labelled: a geometric
// pre-check first (a hand inside the scene at the pregrasp or grasp pose is a failure without
// physics), else the floating-gripper physics trial; whether the arm could execute it is recorded.
// One zstd-framed JSON record per scene is appended to the shard file; a rerun resumes after the
// last complete scene. Progress with ETA on stderr. --merge appends the scenes of other shard files
// (a part of the range run by another job or machine, with the same settings) instead of generating.

#include "agdds/cli/cli.hpp"
#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "agdds/arm_sim/arm_world.hpp"
#include "grasp_dataset_io.hpp"
#include "grasp_dataset_scene.hpp"

namespace agdds {
namespace {

using nlohmann::json;
using grasp_dataset::SceneChoice;
using grasp_dataset::scene_choice;
using grasp_dataset::split_of;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

std::string format_duration(double s) {
  char buf[32];
  if (s >= 3600) std::snprintf(buf, sizeof(buf), "%dh%02dm", static_cast<int>(s / 3600), static_cast<int>(s / 60) % 60);
  else std::snprintf(buf, sizeof(buf), "%dm%02ds", static_cast<int>(s / 60), static_cast<int>(s) % 60);
  return buf;
}

int run(int argc, char** argv) {
  agdds::cli::App app{"Grasp-model training data: seeded scenes, maps after 2-5 views, labelled grasps (zstd JSON records)"};
  std::string seeds = "0:10", out_dir = "data/grasp_dataset", out_file;
  grasp_dataset::SceneSettings s;
  bool quick = false, list = false;
  std::vector<std::string> merge_files;
  app.add_option("--seeds", seeds, "scene seeds FIRST:END (END excluded); one shard file per range");
  app.add_option("--out-dir", out_dir, "folder of the shard files (created)");
  app.add_option("--out", out_file, "shard file (default: OUT_DIR/shard_FIRST_END.zst)");
  app.add_option("--antipodal", s.antipodal, "clear antipodal candidates labelled by physics per scene")
      ->check(agdds::cli::Range(0, 10000));
  app.add_option("--perturbed", s.perturbed, "clear perturbed candidates labelled by physics per scene")
      ->check(agdds::cli::Range(0, 10000));
  app.add_option("--random", s.random, "random candidates near the target per scene")->check(agdds::cli::Range(0, 10000));
  app.add_option("--steps-per-view", s.steps_per_view, "mapping steps after each view (the service's 1000)")
      ->check(agdds::cli::Range(0, 100000));
  app.add_option("--threads", s.threads, "mapping threads (results do not depend on it)")->check(agdds::cli::Range(1, 64));
  app.add_option("--merge", merge_files,
                 "append the scenes of these shard files (same settings) that are in --seeds and not yet in the shard, "
                 "in seed order, and exit: a range generated in parts by several jobs or machines")
      ->check(agdds::cli::ExistingFile);
  app.add_flag("--list", list, "print each seed's scene kind, object count and split, and exit");
  app.add_flag("--quick", quick, "tests: 50 mapping steps, up to 4 + 2 antipodal, 4 + 2 perturbed, 4 random candidates (unless given)");
  AGDDS_CLI_PARSE(app, argc, argv);
  if (quick) {  // smaller defaults; options given explicitly still win
    if (!app.count("--steps-per-view")) s.steps_per_view = 50;
    if (!app.count("--antipodal")) s.antipodal = 4;
    if (!app.count("--perturbed")) s.perturbed = 4;
    if (!app.count("--random")) s.random = 4;
    s.antipodal_pool = 64, s.antipodal_blocked = 2, s.perturbed_tries = 16, s.perturbed_blocked = 2;
  }
  std::uint64_t first = 0, end = 0;
  if (std::sscanf(seeds.c_str(), "%lu:%lu", &first, &end) != 2 || end <= first)
    throw std::runtime_error("--seeds must be FIRST:END with END > FIRST, e.g. 0:10");
  if (list) {
    for (std::uint64_t seed = first; seed < end; ++seed) {
      const SceneChoice c = scene_choice(seed);
      std::printf("%llu %s %d %s\n", (unsigned long long)seed, c.kind.c_str(), c.objects, split_of(seed));
    }
    return 0;
  }
  if (out_file.empty()) {
    std::filesystem::create_directories(out_dir);
    char name[64];
    std::snprintf(name, sizeof(name), "shard_%06lu_%06lu.zst", first, end);
    out_file = out_dir + "/" + name;
  } else if (!std::filesystem::path(out_file).parent_path().empty()) {
    std::filesystem::create_directories(std::filesystem::path(out_file).parent_path());
  }

  json header = {{"type", "header"}, {"tool", "agdds_grasp_dataset"}, {"format", 1},
                 {"seeds", {first, end}}, {"settings", s.to_json()}};
  std::set<std::uint64_t> done;
  if (std::filesystem::exists(out_file) && std::filesystem::file_size(out_file) > 0) {
    const auto records = grasp_dataset::read_shard(out_file, true);
    // A shard resumes with the settings it was started with unless some were given here: the
    // defaults may have changed since, and one shard must not mix two kinds of scene.
    const bool settings_given = quick || app.count("--antipodal") || app.count("--perturbed") ||
                                app.count("--random") || app.count("--steps-per-view");
    if (!settings_given && !records.empty() && records[0].contains("settings") && records[0] != header) {
      const json theirs = records[0]["settings"];
      try {
        const int threads = s.threads;
        s = grasp_dataset::SceneSettings::from_json(theirs);
        s.threads = threads;
        header["settings"] = s.to_json();
        std::fprintf(stderr, "resuming with the shard's own settings: %s\n", theirs.dump().c_str());
      } catch (const json::exception&) {  // an older header without some field: refused below
      }
    }
    if (records.empty() || records[0] != header)
      throw std::runtime_error(out_file + " was written with other seeds or settings (header there: " +
                               (records.empty() ? std::string("none") : records[0].dump()) + ", here: " + header.dump() +
                               "); choose another --out");
    for (std::size_t i = 1; i < records.size(); ++i) done.insert(records[i].at("seed").get<std::uint64_t>());
    std::fprintf(stderr, "resuming %s: %zu of %lu scenes done\n", out_file.c_str(), done.size(), end - first);
  }
  if (!merge_files.empty()) {
    std::map<std::uint64_t, json> incoming;  // by seed: appended in seed order
    for (const std::string& f : merge_files) {
      const auto records = grasp_dataset::read_shard(f);
      if (records.empty() || !records[0].contains("settings") || records[0]["settings"] != header["settings"])
        throw std::runtime_error(f + " was written with other settings than " + out_file + " (there: " +
                                 (records.empty() ? std::string("no header") : records[0].value("settings", json()).dump()) +
                                 ", here: " + header["settings"].dump() + "): nothing merged");
      for (std::size_t i = 1; i < records.size(); ++i) {
        const auto seed = records[i].at("seed").get<std::uint64_t>();
        if (seed >= first && seed < end && !done.count(seed)) incoming.emplace(seed, records[i]);
      }
    }
    if (!std::filesystem::exists(out_file) || std::filesystem::file_size(out_file) == 0)
      grasp_dataset::append_record(out_file, header);
    for (const auto& [seed, rec] : incoming) grasp_dataset::append_record(out_file, rec);
    std::fprintf(stderr, "merged %zu scenes into %s: %zu of %lu scenes done\n", incoming.size(), out_file.c_str(),
                 done.size() + incoming.size(), end - first);
    return 0;
  }
  if (!std::filesystem::exists(out_file) || std::filesystem::file_size(out_file) == 0)
    grasp_dataset::append_record(out_file, header);

  arm_sim::WorldConfig wc;
  wc.urdf_path = std::string(AGDDS_ARM_SIM_MODELS_DIR) + "/panda_like.urdf";
  arm_sim::ArmWorld world(wc);
  const robot::RobotDescription robot = robot::parse_urdf_file(wc.urdf_path);
  const auto t0 = Clock::now();
  int ran = 0;
  const int todo = static_cast<int>(end - first - done.size());
  for (std::uint64_t seed = first; seed < end; ++seed) {
    if (done.count(seed)) continue;
    std::fprintf(stderr, "scene %d/%d (seed %llu)\n", ran + 1, todo, (unsigned long long)seed);
    json rec;
    try {
      rec = grasp_dataset::generate_scene_record(seed, s, robot, world);
    } catch (const std::exception& e) {
      // Recorded so the seed is not retried forever; training skips such records.
      rec = {{"type", "scene"}, {"seed", seed}, {"error", e.what()}};
      std::fprintf(stderr, "  seed %llu skipped: %s\n", (unsigned long long)seed, e.what());
    }
    grasp_dataset::append_record(out_file, rec);
    ++ran;
    const double elapsed = seconds_since(t0);
    std::fprintf(stderr, "scene %d/%d done: %s elapsed, ETA %s\n", ran, todo, format_duration(elapsed).c_str(),
                 format_duration(elapsed / ran * (todo - ran)).c_str());
  }
  std::printf("%s: %d scenes added (%zu before), %.0f s\n", out_file.c_str(), ran, done.size(), seconds_since(t0));
  return 0;
}

}  // namespace
}  // namespace agdds

int main(int argc, char** argv) {
  try {
    return agdds::run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "agdds_grasp_dataset: %s\n", e.what());
    return 1;
  }
}
