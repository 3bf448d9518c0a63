// agdds_play: replays an MCAP recording of agdds_record onto DDS. Each selected channel gets a
// writer of the recorder's opaque type (type name only, tools/recorder/opaque_type.hpp) with the
// "<qos_class>.writer" profile named in the channel metadata, and each message's serialized CDR
// (encapsulation included, as recorded) is written unchanged at its recorded log time, scaled by
// --rate. Several files, or a directory (its *.mcap by name), play as one recording: the parts
// of a split recording, merged by log time, channels matched by topic.
//
//   agdds_play run.mcap [more.mcap ... | DIR] [--rate 2] [--include 'ag/bench/*'] [--exclude ...] [--start-offset 1.5]
//                       [--loop] [--start-paused] [--wait-readers-s 5] [--force] [--include-status] [--live-check-s 2]
//
// Guard: before playing it listens on the domain for ServiceStatus heartbeats (dds::heard_services).
// When services of ours are live there it names them and refuses (exit code 3), because the
// recorded requests, frames and maps would reach them and mix with their own; --force plays anyway
// (with a warning), and at a terminal it asks first. Service heartbeats and lifecycle commands
// (ag/service/status, ag/service/command/*) are not replayed unless --include-status: a replayed
// heartbeat makes a service look alive, and a replayed SHUTDOWN would stop live services.
//
// Prints a progress line per second and a summary with the replay timing error: the p50/p99/max
// of |actual - scheduled| time at which write() was called. SIGINT/SIGTERM stop cleanly.
// With --start-paused, commands are read from stdin, one per line: "s" or " " (or an empty line)
// sends the next message, "p" pauses/resumes, "q" quits. When stdin reaches its end (</dev/null,
// a closed pipe) no command can come any more: a paused player says so and plays the rest.

#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <fastdds/dds/core/status/PublicationMatchedStatus.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <spdlog/spdlog.h>

#include "agdds/dds/cli.hpp"
#include "agdds/dds/node.hpp"
#include "agdds/dds/shutdown.hpp"
#include "agdds/dds/status_publisher.hpp"
#include "agdds/dds/topics.hpp"
#include "agdds/mcap/reader.hpp"
#include "agdds/mcap/recording_files.hpp"
#include "opaque_type.hpp"
#include "topic_filter.hpp"

// Inside namespace agdds so that `dds::` means agdds::dds (Fast DDS declares a global ::dds).
namespace agdds {
namespace {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;
using Clock = std::chrono::steady_clock;

struct PlayChannel {
  std::string topic, type_name, qos_class;
  size_t max_size = 0;
  uint64_t count = 0;
  fdds::DataWriter* writer = nullptr;
};

struct Item {
  size_t channel;  ///< index into the played channels
  uint64_t log_time_ns;
  recorder::SerializedSample sample;
};

// The QoS class of a channel: the recorder's metadata, else the catalogue entry of its topic.
std::string qos_class_of(const mcap::Channel& ch) {
  auto it = ch.metadata.find("qos_class");
  if (it != ch.metadata.end() && !it->second.empty()) return it->second;
  for (const dds::TopicInfo& t : dds::topics::all())
    if (t.name == ch.topic) return t.qos;
  return "";
}

std::string type_name_of(const mcap::Reader& r, const mcap::Channel& ch) {
  auto it = ch.metadata.find("type_name");
  if (it != ch.metadata.end() && !it->second.empty()) return it->second;
  auto s = r.schemas().find(ch.schema_id);
  return s != r.schemas().end() ? s->second.name : "";
}

// Interactive control (only with --start-paused): a thread polls stdin for command lines.
struct Control {
  std::atomic<bool> paused{false};
  std::atomic<int> steps{0};
  std::atomic<bool> done{false};
  std::atomic<bool> quit{false};  ///< "q" was read (the summary says so rather than "signal")
  std::thread thread;

  void start() {
    thread = std::thread([this] {
      std::string line;
      while (!done && !dds::shutdown_requested()) {
        pollfd p{STDIN_FILENO, POLLIN, 0};
        if (::poll(&p, 1, 100) <= 0) continue;
        char c;
        const ssize_t n = ::read(STDIN_FILENO, &c, 1);
        if (n <= 0) {
          // No command can come any more: staying paused would hang until a signal (e.g. stdin
          // from /dev/null, or a closed pipe). Play the rest at the recorded timing instead.
          if (paused) {
            paused = false;
            spdlog::warn("player: stdin closed (end of file) while paused: no more step/pause commands can come, so "
                         "playing the rest at the recorded timing");
          }
          return;
        }
        if (c != '\n') {
          line += c;
          continue;
        }
        const std::string cmd = line;
        line.clear();
        if (cmd.empty() || cmd == " " || cmd == "s" || cmd == "space") {
          if (paused) ++steps;  // a step only means something while paused
        } else if (cmd == "p") {
          paused = !paused;
          std::printf("%s\n", paused ? "paused" : "playing");
        } else if (cmd == "q") {
          quit = true;  // before the shutdown, so the summary says what stopped it
          dds::request_shutdown();
        } else {
          std::printf("commands: s (or space, or empty line) = step, p = pause/resume, q = quit\n");
        }
      }
    });
  }
  ~Control() {
    done = true;
    if (thread.joinable()) thread.join();
  }
};

// Topics of the lifecycle (heartbeats, commands and their replies): not replayed by default.
bool is_lifecycle_topic(const std::string& topic) {
  return topic == dds::topics::service_status().name || topic == dds::topics::service_command_request().name ||
         topic == dds::topics::service_command_reply().name;
}

// Exit code when live services are found and the user did not --force (nor confirm at a terminal).
constexpr int kExitLiveServices = 3;

// "arm_sim (host:123, READY), mapping (host:456, BUSY)"
std::string describe_services(const std::vector<msg::ServiceStatus>& services) {
  std::string out;
  for (const msg::ServiceStatus& s : services) {
    if (!out.empty()) out += ", ";
    out += s.service_name().to_string() + " (" + s.instance_id().to_string() + ", " + dds::to_string(s.state()) + ")";
  }
  return out;
}

// The services of ours live on the domain: heard within `listen`, their last word not STOPPING.
// A participant of its own, gone before the player's Node makes its writers: its typed status
// topic must not be the topic an opaque status writer (--include-status) is created on.
std::vector<msg::ServiceStatus> live_services(const dds::DdsOptions& options, double listen_s) {
  dds::Node probe("agdds_play_check", options);
  std::vector<msg::ServiceStatus> live;
  for (msg::ServiceStatus& s : dds::heard_services(probe, std::chrono::milliseconds(static_cast<int64_t>(listen_s * 1000))))
    if (s.state() != msg::SERVICE_STOPPING) live.push_back(std::move(s));
  return live;
}

// At a terminal (stdin and stderr): asks whether to play anyway. Anything but y/yes is no.
bool confirm_at_terminal() {
  if (!::isatty(STDIN_FILENO) || !::isatty(STDERR_FILENO)) return false;
  std::fprintf(stderr, "agdds_play: play onto the live services anyway? [y/N] ");
  std::fflush(stderr);
  // Byte by byte from the fd, so nothing after the answer is buffered away from --start-paused.
  std::string answer;
  char c;
  while (::read(STDIN_FILENO, &c, 1) == 1 && c != '\n') answer += c;
  return answer == "y" || answer == "Y" || answer == "yes";
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t i = std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size() - 1) + 0.5));
  return v[i];
}

// Sleeps until `target`; returns false early when shutdown is requested or playback gets paused.
// Coarse waits on the shutdown condition, then short sleeps, then a yielding spin for the last 200 us.
bool sleep_until(Clock::time_point target, const Control& control) {
  using namespace std::chrono;
  for (;;) {
    if (dds::shutdown_requested() || control.paused) return false;
    const auto left = target - Clock::now();
    if (left <= nanoseconds(0)) return true;
    if (left > milliseconds(3))
      dds::wait_for_shutdown(std::min(duration_cast<milliseconds>(left) - milliseconds(2), milliseconds(50)));
    else if (left > microseconds(200))
      std::this_thread::sleep_for(left - microseconds(150));
    else
      std::this_thread::yield();
  }
}

int run(int argc, char** argv) {
  dds::install_shutdown_signals();
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  agdds::cli::App app("Replay an MCAP recording (agdds_record) onto DDS with its original timing");
  dds::DdsOptions dds_options;
  dds::add_dds_cli_options(app, dds_options);
  std::vector<std::string> paths;
  std::vector<std::string> include, exclude;
  double rate = 1.0, start_offset_s = 0.0, wait_readers_s = 5.0, live_check_s = 2.0;
  bool loop = false, start_paused = false, force = false, include_status = false;
  app.add_option("files", paths, "MCAP files or directories of one recording (the parts of a split recording)")
      ->required()
      ->check(agdds::cli::ExistingPath);
  app.add_option("--rate", rate, "playback speed factor (2 = twice as fast)")->check(agdds::cli::Range(1e-3, 1e3));
  app.add_option("--include", include, "glob of topics to play (repeatable; default: all)")->allow_extra_args(false);
  app.add_option("--exclude", exclude, "glob of topics not to play (repeatable)")->allow_extra_args(false);
  app.add_option("--start-offset", start_offset_s, "skip the first S seconds of the recording")->check(agdds::cli::NonNegativeNumber);
  app.add_flag("--loop", loop, "start again from the offset at the end, until SIGINT");
  app.add_flag("--start-paused", start_paused,
               "start paused; read s/space (step), p (pause/resume), q from stdin (at its end: play the rest)");
  app.add_option("--wait-readers-s", wait_readers_s,
                 "wait up to this long for every played topic to have a matched reader")->check(agdds::cli::NonNegativeNumber);
  app.add_flag("--force", force,
               "play even when services of ours are live on the domain (their heartbeats are heard); without it "
               "the player names them and exits with code 3 (at a terminal it asks first)");
  app.add_flag("--include-status", include_status,
               "also replay service heartbeats and lifecycle commands (ag/service/status, ag/service/command/*), "
               "which are not replayed by default");
  app.add_option("--live-check-s", live_check_s,
                 "listen this long for heartbeats of live services before playing (0: no check)")
      ->check(agdds::cli::NonNegativeNumber);
  AGDDS_CLI_PARSE(app, argc, argv);
  dds::setup_logging("agdds_play", dds_options.log_level);

  // Selected channels (by topic, across all files), then their messages in log-time order (file
  // order within equal times).
  std::vector<PlayChannel> channels;
  std::map<std::string, size_t> channel_of_topic;
  std::vector<Item> items;
  std::set<std::string> skipped_lifecycle;  // said once per topic, not once per file
  uint64_t file_start_ns = UINT64_MAX;
  for (const std::string& path : mcap::recording_files(paths)) {
    const mcap::Reader file(path);
    if (!file.has_summary()) spdlog::warn("player: {} has no summary ({}); playing what it holds", path, file.recovery_note());
    std::map<uint16_t, size_t> played;  // this file's channel id -> index in `channels`
    for (const auto& [id, ch] : file.channels()) {
      if (!recorder::topic_selected(ch.topic, include, exclude)) continue;
      if (!include_status && is_lifecycle_topic(ch.topic)) {
        if (skipped_lifecycle.insert(ch.topic).second)
          spdlog::log(include.empty() ? spdlog::level::info : spdlog::level::warn,
                      "player: not replaying {} (service heartbeats and lifecycle commands; --include-status replays them)",
                      ch.topic);
        continue;
      }
      if (ch.message_encoding != "cdr") {
        spdlog::warn("player: skipping {} in {}: message encoding '{}' is not cdr", ch.topic, path, ch.message_encoding);
        continue;
      }
      PlayChannel pc{ch.topic, type_name_of(file, ch), qos_class_of(ch)};
      if (pc.type_name.empty() || pc.qos_class.empty()) {
        spdlog::warn("player: skipping {}: no type name or QoS class in the recording or the catalogue", ch.topic);
        continue;
      }
      auto known = channel_of_topic.find(ch.topic);
      if (known == channel_of_topic.end()) {
        known = channel_of_topic.emplace(ch.topic, channels.size()).first;
        channels.push_back(pc);
      } else if (channels[known->second].type_name != pc.type_name || channels[known->second].qos_class != pc.qos_class) {
        throw std::runtime_error("topic " + ch.topic + " has type " + pc.type_name + " (" + pc.qos_class + ") in " + path +
                                 " but " + channels[known->second].type_name + " (" + channels[known->second].qos_class +
                                 ") in an earlier file");
      }
      played[id] = known->second;
    }
    file.for_each_message([&](const mcap::Message& m) {
      file_start_ns = std::min(file_start_ns, m.log_time_ns);
      auto it = played.find(m.channel_id);
      if (it == played.end()) return;
      if (m.data.size() < 4) {
        spdlog::warn("player: skipping a {}-byte message on {} (no CDR encapsulation)", m.data.size(), channels[it->second].topic);
        return;
      }
      items.push_back({it->second, m.log_time_ns, {m.data}});
    });
  }
  std::stable_sort(items.begin(), items.end(), [](const Item& a, const Item& b) { return a.log_time_ns < b.log_time_ns; });
  const uint64_t offset_ns = static_cast<uint64_t>(start_offset_s * 1e9);
  const uint64_t base_ns = file_start_ns == UINT64_MAX ? 0 : file_start_ns + offset_ns;
  items.erase(items.begin(), std::lower_bound(items.begin(), items.end(), base_ns,
                                              [](const Item& a, uint64_t t) { return a.log_time_ns < t; }));
  for (const Item& it : items) {
    PlayChannel& c = channels[it.channel];
    c.max_size = std::max(c.max_size, it.sample.bytes.size());
    ++c.count;
  }
  size_t channels_with_messages = 0;
  for (const PlayChannel& c : channels) channels_with_messages += c.count ? 1 : 0;
  if (items.empty()) {
    std::printf("summary: nothing to play (no message of a selected topic after the start offset)\n");
    return 0;
  }

  // The guard: refuse to mix a recording into live services unless told to.
  if (live_check_s > 0) {
    const std::vector<msg::ServiceStatus> live = live_services(dds_options, live_check_s);
    if (dds::shutdown_requested()) return 0;
    if (!live.empty()) {
      const std::string names = describe_services(live);
      const int domain = dds::resolve_domain_id(dds_options);
      if (force) {
        spdlog::warn("player: --force: playing onto domain {} although {} service{} of ours {} live there: {}", domain,
                     live.size(), live.size() == 1 ? "" : "s", live.size() == 1 ? "is" : "are", names);
      } else {
        std::fprintf(stderr,
                     "agdds_play: %zu service%s of ours %s live on domain %d: %s. Replaying the recording would send "
                     "its requests, frames and maps to %s, mixed with %s own.\n",
                     live.size(), live.size() == 1 ? "" : "s", live.size() == 1 ? "is" : "are", domain, names.c_str(),
                     live.size() == 1 ? "it" : "them", live.size() == 1 ? "its" : "their");
        if (!confirm_at_terminal()) {
          std::fprintf(stderr,
                       "agdds_play: refusing to play: stop %s, replay onto another --domain, or pass --force to play "
                       "anyway\n",
                       live.size() == 1 ? "it" : "them");
          return kExitLiveServices;
        }
        spdlog::warn("player: confirmed at the terminal: playing onto the live services");
      }
    }
  }

  dds::Node node("agdds_play", dds_options);
  for (PlayChannel& c : channels) {
    if (!c.count) continue;  // no writer for a channel with nothing to send
    fdds::DataWriterQos qos;
    const std::string profile = c.qos_class + ".writer";
    if (node.publisher()->get_datawriter_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK)
      throw std::runtime_error("no DDS profile '" + profile + "' for topic " + c.topic);
    // The opaque type has no fixed size: payloads are sized per sample.
    qos.endpoint().history_memory_policy = eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
    // No data-sharing, even for the `large` class: a player writes right after its readers match,
    // and a data-sharing reader that matches back later counts those samples as lost and acks
    // them (docs/architecture.md, QoS classes); through the transports they are repaired.
    qos.data_sharing().off();
    const uint32_t initial = static_cast<uint32_t>(c.max_size);
    fdds::Topic* t = node.topic_by_type(c.topic, [&] { return fdds::TypeSupport(new recorder::OpaqueType(c.type_name, initial)); });
    c.writer = node.publisher()->create_datawriter(t, qos);
    if (!c.writer) throw std::runtime_error("cannot create a writer for " + c.topic + node.refusal_hint("publishing"));
    spdlog::info("player: {} ({}, {}): {} messages", c.topic, c.type_name, profile, c.count);
  }

  // Wait for readers (every played topic matched at least once, or the timeout).
  const auto wait_end = Clock::now() + std::chrono::milliseconds(static_cast<int64_t>(wait_readers_s * 1000));
  auto unmatched = [&] {
    std::vector<std::string> out;
    for (const PlayChannel& c : channels) {
      if (!c.writer) continue;
      fdds::PublicationMatchedStatus s;
      c.writer->get_publication_matched_status(s);
      if (s.current_count < 1) out.push_back(c.topic);
    }
    return out;
  };
  while (!unmatched().empty() && Clock::now() < wait_end && !dds::wait_for_shutdown(std::chrono::milliseconds(20))) {
  }
  for (const std::string& t : unmatched()) spdlog::warn("player: {} has no matched reader; playing anyway", t);
  std::this_thread::sleep_for(node.match_settle());  // the other sides match these writers back (node.hpp)

  Control control;
  if (start_paused) {
    control.paused = true;
    std::printf("paused: s (or space, or empty line) + Enter steps, p resumes/pauses, q quits\n");
    control.start();  // after the prompt: at end of stdin it says at once that it plays instead
  }

  const double span_s = static_cast<double>(items.back().log_time_ns - base_ns) * 1e-9;
  std::printf("playing %zu messages on %zu topics, %.3f s of recording from offset %.3f s, rate %g%s\n", items.size(),
              channels_with_messages, span_s, start_offset_s, rate, loop ? ", looping" : "");
  auto scheduled_offset = [&](const Item& it) {
    return std::chrono::nanoseconds(static_cast<int64_t>(static_cast<double>(it.log_time_ns - base_ns) / rate));
  };
  std::vector<double> errors_ms;
  errors_ms.reserve(items.size());
  uint64_t sent = 0, failed = 0, stepped = 0;
  const auto play_start = Clock::now();
  auto next_progress = play_start + std::chrono::seconds(1);
  int iteration = 0;
  bool stopped = false;
  while (!stopped) {
    Clock::time_point t0 = Clock::now();
    for (size_t i = 0; i < items.size() && !stopped;) {
      const Item& item = items[i];
      bool timed = true;
      if (control.paused) {
        while (control.paused && control.steps == 0 && !dds::shutdown_requested())
          std::this_thread::sleep_for(std::chrono::milliseconds(10));
        if (dds::shutdown_requested()) break;
        if (control.steps > 0) {
          --control.steps;
          timed = false;  // a stepped message goes now, and does not count in the timing error
          ++stepped;
        }
        t0 = Clock::now() - scheduled_offset(item);  // resume the timeline from this message
      }
      const Clock::time_point target = t0 + scheduled_offset(item);
      if (timed && !sleep_until(target, control)) {
        if (dds::shutdown_requested()) break;
        continue;  // paused while waiting: handle it above
      }
      const Clock::time_point now = Clock::now();
      if (!channels[item.channel].writer->write(const_cast<recorder::SerializedSample*>(&item.sample))) {
        ++failed;
        spdlog::warn("player: write on {} failed", channels[item.channel].topic);
      }
      if (timed) errors_ms.push_back(std::chrono::duration<double, std::milli>(now - target).count());
      ++sent;
      ++i;
      if (now >= next_progress || (i == items.size() && !loop)) {
        next_progress = now + std::chrono::seconds(1);
        std::printf("progress: %zu/%zu sent%s, elapsed %.2f s\n", i, items.size(),
                    loop ? (", loop " + std::to_string(iteration + 1)).c_str() : "",
                    std::chrono::duration<double>(now - play_start).count());
      }
    }
    stopped = stopped || dds::shutdown_requested() || !loop;
    ++iteration;
  }
  const double elapsed = std::chrono::duration<double>(Clock::now() - play_start).count();
  // Reliable readers get what was written before the writers go away.
  for (PlayChannel& c : channels)
    if (c.writer) c.writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(5, 0));
  for (double& e : errors_ms) e = std::abs(e);
  double max_err = errors_ms.empty() ? 0.0 : *std::max_element(errors_ms.begin(), errors_ms.end());
  std::printf("summary: sent %llu messages (%zu per pass, %d pass%s, %llu failed, %llu stepped) in %.3f s%s; "
              "timing error |actual - scheduled| p50 %.3f ms p99 %.3f ms max %.3f ms over %zu timed messages\n",
              static_cast<unsigned long long>(sent), items.size(), iteration, iteration == 1 ? "" : "es",
              static_cast<unsigned long long>(failed), static_cast<unsigned long long>(stepped), elapsed,
              !dds::shutdown_requested() ? "" : control.quit ? " (stopped by q)" : " (stopped by signal)",
              percentile(errors_ms, 0.5),
              percentile(errors_ms, 0.99), max_err, errors_ms.size());
  for (PlayChannel& c : channels)
    if (c.writer) node.publisher()->delete_datawriter(c.writer);
  return failed ? 1 : 0;
}

}  // namespace
}  // namespace agdds

int main(int argc, char** argv) {
  try {
    return agdds::run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "agdds_play: %s\n", e.what());
    return 1;
  }
}
