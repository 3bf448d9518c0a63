// orchestrator: runs active-grasp episodes against the running services (episode_runner.hpp) and
// writes a report per episode. Several episodes (--episodes) use seeds seed, seed + 1, ...; one
// that fails (a service missing, timing out, refusing) is reported with the reason and the next
// one still runs. Episode ids are unique per run (a token of the run after the seed), so that
// services and this process never take another run's map, grasps or frames for this episode's.
// --results appends one JSON line per episode and skips the (method, tag, scene, seed, objects)
// already completed there (the benchmark resumes with it).
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>

#include <unistd.h>

#include "agdds/dds/cli.hpp"
#include "agdds/dds/shutdown.hpp"
#include "episode_report.hpp"
#include "episode_runner.hpp"

namespace {

namespace fs = std::filesystem;
using agdds::orchestrator::EpisodeOptions;

// What identifies an episode across runs (the episode id does not: it carries the run's token).
std::string episode_key(const std::string& method, const std::string& tag, const std::string& scene, std::uint32_t seed,
                        std::uint32_t objects) {
  return method + "|" + tag + "|" + scene + "|" + std::to_string(seed) + "|" + std::to_string(objects);
}

// A token unique to this run: 6 hex digits of the clock and the pid.
std::string run_token() {
  const auto ns = std::chrono::system_clock::now().time_since_epoch().count();
  char buf[16];
  std::snprintf(buf, sizeof(buf), "%06llx",
                static_cast<unsigned long long>((static_cast<std::uint64_t>(ns) / 1000 ^ (static_cast<std::uint64_t>(getpid()) << 20)) & 0xffffff));
  return buf;
}

std::set<std::string> episodes_in(const std::string& results) {
  std::set<std::string> done;
  std::ifstream in(results);
  for (std::string line; std::getline(in, line);) {
    if (line.empty()) continue;
    try {
      const auto j = nlohmann::json::parse(line);
      if (j.value("completed", false))
        done.insert(episode_key(j.at("method"), j.value("tag", std::string()), j.at("scene"), j.at("seed"), j.at("num_objects")));
    } catch (const std::exception&) {
      // A line cut by an interrupted run: that episode runs again.
    }
  }
  return done;
}

}  // namespace

int main(int argc, char** argv) {
  agdds::dds::install_shutdown_signals();
  agdds::cli::App app{"Run active-grasp episodes across the services and write a report per episode"};
  // A flag given twice takes the last value: agdds_launch appends the caller's arguments after the spec's.
  app.last_value_wins();
  agdds::dds::DdsOptions dds_options;
  agdds::dds::add_dds_cli_options(app, dds_options);
  EpisodeOptions o;
  agdds::orchestrator::ServiceTimeouts timeouts;
  std::string out_dir = "out/episode", episode_id, results, tag;
  std::vector<std::string> methods;
  int episodes = 1;
  app.add_option("--episode-id", episode_id,
                 "id of the episode (one episode only; default: <method>[-<tag>]-<scene>-s<seed>-<token of this run>)");
  app.add_option("--scene", o.scene_kind, "pile, packed or single")->check(agdds::cli::IsMember({"pile", "packed", "single"}));
  app.add_option("--seed", o.seed, "scene seed of the first episode (same seed, same scene)");
  app.add_option("--episodes", episodes, "episodes to run, seeds seed .. seed + episodes - 1")->check(agdds::cli::Range(1, 100000));
  app.add_option("--objects", o.num_objects, "objects in the scene")->check(agdds::cli::Range(1, 30));
  std::string method_list = o.method;
  app.add_option("--method", method_list,
                 "view selection: activegrasp, fisherrf, breyer, random or fixed; several, comma-separated, run one "
                 "after the other on each seed's scene");
  app.add_option("--tag", tag, "added to the episode ids (e.g. the setting of an ablation: n128)");
  app.add_option("--fixed-views", o.fixed_views, "initial fixed views")->check(agdds::cli::Range(1, 8));
  app.add_option("--active-views", o.active_views, "actively selected views")->check(agdds::cli::Range(0, 8));
  app.add_option("--candidates", o.candidates, "candidate views per active step")->check(agdds::cli::Range(1, 4096));
  app.add_option("--lambda", o.lambda, "prior precision of the view score")->check(agdds::cli::PositiveNumber);
  app.add_option("--ig-grasps", o.ig_grasps, "grasps sampled for the entropy gradient (N)")->check(agdds::cli::Range(1, 4096));
  app.add_option("--ig-steps", o.ig_steps, "Langevin steps T for the entropy gradient")->check(agdds::cli::Range(1, 1000));
  app.add_option("--ig-fit-steps", o.ig_fit_steps, "noise-free steps T_fit for the entropy gradient")->check(agdds::cli::Range(0, 1000));
  app.add_option("--exec-grasps", o.exec_grasps, "grasps sampled for execution")->check(agdds::cli::Range(1, 4096));
  app.add_option("--exec-steps", o.exec_steps, "Langevin steps T for execution")->check(agdds::cli::Range(1, 1000));
  app.add_option("--exec-fit-steps", o.exec_fit_steps, "noise-free steps for execution")->check(agdds::cli::Range(0, 1000));
  app.add_option("--execute-top", o.execute_top, "best grasps sent to arm_sim, which runs the first it can reach")
      ->check(agdds::cli::Range(1, 4096));
  double min_grasp_width_mm = 0;
  app.add_option("--min-grasp-width-mm", min_grasp_width_mm,
                 "grasps narrower than this (the target's extent between the fingers, as inference predicts it) are "
                 "not sent to arm_sim; 0: every grasp")
      ->check(agdds::cli::Range(0.0, 100.0));
  app.add_option("--out", out_dir, "folder of the report and pictures (several episodes: a sub-folder each)");
  app.add_option("--results", results, "append one JSON line per episode here; episodes already completed in it are skipped");
  app.add_option("--service-timeout-s", timeouts.discovery_s, "how long to wait for a service to be there");
  app.add_option("--call-timeout-s", timeouts.inference_s, "how long to wait for grasps and for a view selection")
      ->each([&](const std::string&) { timeouts.view_selection_s = timeouts.inference_s; });
  app.add_option("--mapping-timeout-s", timeouts.mapping_s, "how long to wait for the map of the captured views");
  app.add_option("--scene-timeout-s", timeouts.scene_reset_s, "how long to wait for a scene reset (settling a pile)");
  app.add_option("--move-timeout-s", timeouts.camera_move_s, "how long to wait for a camera move");
  app.add_option("--frame-timeout-s", timeouts.frame_s, "how long to wait for the frame after a move");
  app.add_option("--execute-timeout-s", timeouts.grasp_execution_s, "how long to wait for the grasp execution");
  AGDDS_CLI_PARSE(app, argc, argv);
  o.min_grasp_width_m = min_grasp_width_mm / 1000.0;
  agdds::dds::setup_logging("orchestrator", dds_options.log_level);
  if (!episode_id.empty() && episodes > 1) {  // several methods are refused below
    std::fprintf(stderr, "orchestrator: --episode-id names one episode; leave it out with --episodes %d\n", episodes);
    return 2;
  }
  try {
    agdds::dds::Node node("orchestrator", dds_options);
    agdds::orchestrator::EpisodeServices services(node, timeouts);
    const std::set<std::string> done = results.empty() ? std::set<std::string>{} : episodes_in(results);
    for (std::size_t a = 0; a <= method_list.size();) {
      const std::size_t b = std::min(method_list.find(',', a), method_list.size());
      const std::string m = method_list.substr(a, b - a);
      if (m != "activegrasp" && m != "fisherrf" && m != "breyer" && m != "random" && m != "fixed")
        throw std::invalid_argument("unknown method '" + m + "' (activegrasp, fisherrf, breyer, random, fixed)");
      methods.push_back(m);
      a = b + 1;
    }
    if (!episode_id.empty() && methods.size() > 1) throw std::invalid_argument("--episode-id names one episode, not one per method");
    const int total = episodes * static_cast<int>(methods.size());
    const std::string token = run_token();
    int completed = 0, failed = 0, skipped = 0, k = 0;
    double run_s = 0;
    for (int i = 0; i < episodes && !agdds::dds::shutdown_requested(); ++i) {
      for (const std::string& method : methods) {
        if (agdds::dds::shutdown_requested()) break;
        ++k;
        EpisodeOptions e = o;
        e.method = method;
        e.seed = o.seed + static_cast<std::uint32_t>(i);
        e.episode_id = !episode_id.empty() ? episode_id
                                           : method + (tag.empty() ? "" : "-" + tag) + "-" + e.scene_kind + "-s" +
                                                 std::to_string(e.seed) + "-" + token;
        if (done.count(episode_key(method, tag, e.scene_kind, e.seed, e.num_objects))) {
          ++skipped;
          continue;
        }
        e.out_dir = total == 1 ? out_dir : (fs::path(out_dir) / e.episode_id).string();
        const int ran = completed + failed;
        if (total > 1) {
          char eta[64] = "";
          if (ran > 0) std::snprintf(eta, sizeof(eta), ", ETA %.0f min", run_s / ran * (total - k + 1) / 60);
          std::printf("== episode %d of %d: %s%s\n", k, total, e.episode_id.c_str(), eta);
        }
        const auto record = agdds::orchestrator::run_episode(services, e);
        run_s += record.times.total_s;
        agdds::orchestrator::write_report(record);
        services.publish_result(agdds::orchestrator::to_result_msg(record));
        auto line = agdds::orchestrator::summary_line(record);
        if (!tag.empty()) line["tag"] = tag;
        if (!results.empty()) {
          if (fs::path(results).has_parent_path()) fs::create_directories(fs::path(results).parent_path());
          std::ofstream(results, std::ios::app) << line.dump() << "\n";
        }
        record.completed ? ++completed : ++failed;
        std::printf("[%s] %s; report: %s/report.md\n", e.episode_id.c_str(),
                    record.completed ? ("outcome " + line.at("outcome").get<std::string>()).c_str()
                                     : ("FAILED in " + record.failed_phase + ": " + record.failure).c_str(),
                    e.out_dir.c_str());
        std::fflush(stdout);
      }
    }
    if (total > 1 || skipped)
      std::printf("orchestrator: %d completed, %d failed, %d already in %s\n", completed, failed, skipped,
                  results.empty() ? "-" : results.c_str());
    if (agdds::dds::shutdown_requested()) {
      // 128 + the signal, as a shell reports a process the signal ended.
      const int sig = agdds::dds::shutdown_signal();
      std::printf("orchestrator: interrupted by %s; the interrupted episode's report is written\n",
                  sig == SIGTERM ? "SIGTERM" : "SIGINT");
      std::fflush(stdout);
      return 128 + (sig ? sig : SIGINT);
    }
    return failed == 0 ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "orchestrator: %s\n", e.what());
    return 1;
  }
}
