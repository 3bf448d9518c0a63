#include "recording_summary.hpp"

#include <algorithm>
#include <cstdio>
#include <ctime>
#include <map>

namespace agdds::mcap_info {

RecordingSummary summarize(const mcap::Reader& reader, const std::string& path) {
  RecordingSummary s;
  s.paths = {path};
  s.file_bytes = reader.file_size();
  s.has_summary = reader.has_summary();
  if (!reader.recovery_note().empty()) s.recovery_note = path + ": " + reader.recovery_note();
  s.chunks = reader.chunk_indexes().size();
  for (const mcap::ChunkIndex& c : reader.chunk_indexes()) {
    const std::string name = c.compression.empty() ? "none" : c.compression;
    s.compression = s.compression.empty() || s.compression == name ? name : "mixed";
  }
  if (s.compression.empty()) s.compression = "none";
  std::map<uint16_t, TopicSummary> by_channel;
  for (const auto& [id, ch] : reader.channels()) {
    TopicSummary& t = by_channel[id];
    t.topic = ch.topic;
    t.message_encoding = ch.message_encoding;
    if (auto it = reader.schemas().find(ch.schema_id); it != reader.schemas().end()) t.type_name = it->second.name;
    if (auto it = ch.metadata.find("qos_class"); it != ch.metadata.end()) t.qos_class = it->second;
  }
  bool first = true;
  reader.for_each_message([&](const mcap::Message& m) {
    TopicSummary& t = by_channel[m.channel_id];
    ++t.messages;
    t.bytes += m.data.size();
    ++s.messages;
    if (first) s.start_ns = s.end_ns = m.log_time_ns;
    first = false;
    s.start_ns = std::min(s.start_ns, m.log_time_ns);
    s.end_ns = std::max(s.end_ns, m.log_time_ns);
  });
  const double duration_s = 1e-9 * static_cast<double>(s.end_ns - s.start_ns);
  for (auto& [id, t] : by_channel) {
    if (t.topic.empty()) t.topic = "<channel " + std::to_string(id) + " without Channel record>";
    t.rate_hz = duration_s > 0 ? static_cast<double>(t.messages) / duration_s : 0;
    s.topics.push_back(t);
  }
  std::sort(s.topics.begin(), s.topics.end(), [](const auto& a, const auto& b) { return a.topic < b.topic; });
  return s;
}

RecordingSummary merge(const std::vector<RecordingSummary>& parts) {
  if (parts.size() == 1) return parts.front();
  RecordingSummary s;
  s.has_summary = true;
  std::map<std::string, TopicSummary> topics;
  bool first = true;
  for (const RecordingSummary& p : parts) {
    s.paths.insert(s.paths.end(), p.paths.begin(), p.paths.end());
    s.file_bytes += p.file_bytes;
    s.has_summary = s.has_summary && p.has_summary;
    if (!p.recovery_note.empty()) s.recovery_note += (s.recovery_note.empty() ? "" : "\n") + p.recovery_note;
    s.compression = s.compression.empty() || s.compression == p.compression ? p.compression : "mixed";
    s.chunks += p.chunks;
    s.messages += p.messages;
    if (p.messages) {
      s.start_ns = first ? p.start_ns : std::min(s.start_ns, p.start_ns);
      s.end_ns = first ? p.end_ns : std::max(s.end_ns, p.end_ns);
      first = false;
    }
    for (const TopicSummary& t : p.topics) {
      auto [it, inserted] = topics.emplace(t.topic, t);
      if (inserted) continue;
      it->second.messages += t.messages;
      it->second.bytes += t.bytes;
      if (it->second.type_name != t.type_name) it->second.type_name += " / " + t.type_name;  // shows the conflict
    }
  }
  const double duration_s = 1e-9 * static_cast<double>(s.end_ns - s.start_ns);
  for (auto& [name, t] : topics) {
    t.rate_hz = duration_s > 0 ? static_cast<double>(t.messages) / duration_s : 0;
    s.topics.push_back(t);
  }
  return s;
}

namespace {
std::string time_text(uint64_t ns) {
  const std::time_t t = static_cast<std::time_t>(ns / 1000000000ull);
  char buf[64];
  std::strftime(buf, sizeof(buf), "%Y-%m-%d %H:%M:%S", std::localtime(&t));
  char out[96];
  std::snprintf(out, sizeof(out), "%s.%03u (%.3f)", buf, static_cast<unsigned>((ns / 1000000ull) % 1000), 1e-9 * static_cast<double>(ns));
  return out;
}
std::string bytes_text(uint64_t b) {
  char out[32];
  if (b >= 1048576ull) std::snprintf(out, sizeof(out), "%.2f MiB", b / 1048576.0);
  else if (b >= 1024ull) std::snprintf(out, sizeof(out), "%.2f KiB", b / 1024.0);
  else std::snprintf(out, sizeof(out), "%lu B", static_cast<unsigned long>(b));
  return out;
}
}  // namespace

std::string format_summary(const RecordingSummary& s) {
  std::string out;
  char line[1024];
  auto add = [&](const char* fmt, auto... args) {
    std::snprintf(line, sizeof(line), fmt, args...);
    out += line;
  };
  for (size_t i = 0; i < s.paths.size(); ++i) add("%s%s\n", i == 0 ? "Files:             " : "                   ", s.paths[i].c_str());
  add("Bag size:          %s\n", bytes_text(s.file_bytes).c_str());
  add("Storage id:        mcap (%s, %lu chunks, compression %s)\n",
      s.has_summary ? (s.paths.size() > 1 ? "all with summary" : "with summary")
                    : (s.paths.size() > 1 ? "SOME WITHOUT SUMMARY" : "NO SUMMARY"),
      static_cast<unsigned long>(s.chunks), s.compression.c_str());
  if (!s.recovery_note.empty()) {
    size_t start = 0;
    for (bool first = true; start <= s.recovery_note.size(); first = false) {
      const size_t end = std::min(s.recovery_note.find('\n', start), s.recovery_note.size());
      add("%s%s\n", first ? "Recovery:          " : "                   ", s.recovery_note.substr(start, end - start).c_str());
      start = end + 1;
    }
  }
  add("Duration:          %.3f s\n", s.messages ? 1e-9 * static_cast<double>(s.end_ns - s.start_ns) : 0.0);
  if (s.messages) {
    add("Start:             %s\n", time_text(s.start_ns).c_str());
    add("End:               %s\n", time_text(s.end_ns).c_str());
  }
  add("Messages:          %lu\n", static_cast<unsigned long>(s.messages));
  add("Topic information:\n");
  for (const TopicSummary& t : s.topics)
    add("  Topic: %s | Type: %s | Count: %lu | Rate: %.2f Hz | Size: %s | Serialization: %s | QoS: %s\n",
        t.topic.c_str(), t.type_name.c_str(), static_cast<unsigned long>(t.messages), t.rate_hz,
        bytes_text(t.bytes).c_str(), t.message_encoding.c_str(), t.qos_class.empty() ? "-" : t.qos_class.c_str());
  return out;
}

}  // namespace agdds::mcap_info
