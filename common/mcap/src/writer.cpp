#include "agdds/mcap/writer.hpp"

#include <cerrno>
#include <cstring>

#include "agdds/mcap/byte_codec.hpp"
#include "agdds/mcap/compression.hpp"
#include "agdds/mcap/crc32.hpp"

namespace agdds::mcap {
namespace {

std::vector<uint8_t> schema_body(const Schema& s) {
  std::vector<uint8_t> b;
  ByteWriter w(b);
  w.u16(s.id);
  w.string(s.name);
  w.string(s.encoding);
  w.bytes32(s.data);
  return b;
}

std::vector<uint8_t> channel_body(const Channel& c) {
  std::vector<uint8_t> b;
  ByteWriter w(b);
  w.u16(c.id);
  w.u16(c.schema_id);
  w.string(c.topic);
  w.string(c.message_encoding);
  w.string_map(c.metadata);
  return b;
}

}  // namespace

Writer::Writer(const std::string& path, const WriterOptions& options) : path_(path), options_(options) {
  file_ = std::fopen(path.c_str(), "wb");
  if (!file_) throw McapError("mcap: cannot create " + path + ": " + std::strerror(errno));
  put(kMagic, sizeof(kMagic));
  std::vector<uint8_t> body;
  ByteWriter w(body);
  w.string(options_.profile);
  w.string(options_.library);
  put_record(Opcode::kHeader, body);
  if (std::fflush(file_) != 0) throw McapError("mcap: cannot write " + path + ": " + std::strerror(errno));
}

Writer::~Writer() {
  try {
    close();
  } catch (const McapError&) {
  }
  if (file_) std::fclose(file_);
}

void Writer::put(const uint8_t* data, size_t size) {
  if (failed_) throw McapError("mcap: " + path_ + " had a write error; no more data is accepted");
  if (std::fwrite(data, 1, size, file_) != size) {
    failed_ = true;
    throw McapError("mcap: write to " + path_ + " failed at byte " + std::to_string(offset_) + ": " +
                    std::strerror(errno));
  }
  offset_ += size;
}

void Writer::put_record(Opcode op, const std::vector<uint8_t>& body) {
  uint8_t head[9];
  head[0] = static_cast<uint8_t>(op);
  for (int i = 0; i < 8; ++i) head[1 + i] = static_cast<uint8_t>(uint64_t(body.size()) >> (8 * i));
  put(head, sizeof(head));
  put(body.data(), body.size());
}

uint16_t Writer::add_schema(const std::string& name, const std::string& encoding, const std::vector<uint8_t>& data) {
  if (!file_) throw McapError("mcap: add_schema after close");
  if (schemas_.size() >= 65535) throw McapError("mcap: too many schemas");
  Schema s{static_cast<uint16_t>(schemas_.size() + 1), name, encoding, data};
  put_record(Opcode::kSchema, schema_body(s));
  schemas_.push_back(std::move(s));
  return schemas_.back().id;
}

uint16_t Writer::add_channel(uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                             const std::map<std::string, std::string>& metadata) {
  if (!file_) throw McapError("mcap: add_channel after close");
  if (schema_id > schemas_.size()) throw McapError("mcap: channel " + topic + " names unknown schema " + std::to_string(schema_id));
  if (channels_.size() >= 65535) throw McapError("mcap: too many channels");
  Channel c{static_cast<uint16_t>(channels_.size()), schema_id, topic, message_encoding, metadata};
  put_record(Opcode::kChannel, channel_body(c));
  channels_.push_back(std::move(c));
  return channels_.back().id;
}

void Writer::write(uint16_t channel_id, uint32_t sequence, uint64_t log_time_ns, uint64_t publish_time_ns,
                   const uint8_t* data, size_t size) {
  if (!file_) throw McapError("mcap: write after close");
  if (failed_) throw McapError("mcap: " + path_ + " had a write error; no more data is accepted");
  if (channel_id >= channels_.size()) throw McapError("mcap: write to unknown channel " + std::to_string(channel_id));
  if (chunk_records_.empty()) {
    chunk_start_ns_ = log_time_ns;
    chunk_end_ns_ = log_time_ns;
    chunk_records_.reserve(options_.chunk_size_bytes + size + 64);
  }
  chunk_message_index_[channel_id].emplace_back(log_time_ns, chunk_records_.size());
  ByteWriter w(chunk_records_);
  w.u8(static_cast<uint8_t>(Opcode::kMessage));
  w.u64(2 + 4 + 8 + 8 + size);
  w.u16(channel_id);
  w.u32(sequence);
  w.u64(log_time_ns);
  w.u64(publish_time_ns);
  w.raw(data, size);
  chunk_start_ns_ = std::min(chunk_start_ns_, log_time_ns);
  chunk_end_ns_ = std::max(chunk_end_ns_, log_time_ns);

  if (stats_.message_count == 0) {
    stats_.message_start_time_ns = log_time_ns;
    stats_.message_end_time_ns = log_time_ns;
  }
  stats_.message_start_time_ns = std::min(stats_.message_start_time_ns, log_time_ns);
  stats_.message_end_time_ns = std::max(stats_.message_end_time_ns, log_time_ns);
  ++stats_.message_count;
  ++stats_.channel_message_counts[channel_id];

  if (chunk_records_.size() >= options_.chunk_size_bytes) flush_chunk();
}

void Writer::flush_chunk() {
  if (chunk_records_.empty()) return;
  const std::vector<uint8_t> compressed = compress(options_.compression, chunk_records_.data(), chunk_records_.size());
  ChunkIndex index;
  index.message_start_time_ns = chunk_start_ns_;
  index.message_end_time_ns = chunk_end_ns_;
  index.chunk_start_offset = offset_;
  index.compression = compression_name(options_.compression);
  index.compressed_size = compressed.size();
  index.uncompressed_size = chunk_records_.size();

  std::vector<uint8_t> head;
  ByteWriter w(head);
  const std::string& comp = index.compression;
  const uint64_t body_len = 8 + 8 + 8 + 4 + 4 + comp.size() + 8 + compressed.size();
  w.u8(static_cast<uint8_t>(Opcode::kChunk));
  w.u64(body_len);
  w.u64(chunk_start_ns_);
  w.u64(chunk_end_ns_);
  w.u64(chunk_records_.size());
  w.u32(crc32(chunk_records_.data(), chunk_records_.size()));
  w.string(comp);
  w.u64(compressed.size());
  put(head.data(), head.size());
  put(compressed.data(), compressed.size());
  index.chunk_length = 1 + 8 + body_len;

  const uint64_t indexes_start = offset_;
  for (const auto& [channel, entries] : chunk_message_index_) {
    std::vector<uint8_t> body;
    ByteWriter mw(body);
    mw.u16(channel);
    mw.u32(static_cast<uint32_t>(entries.size() * 16));
    for (const auto& [t, off] : entries) {
      mw.u64(t);
      mw.u64(off);
    }
    index.message_index_offsets[channel] = offset_;
    put_record(Opcode::kMessageIndex, body);
  }
  index.message_index_length = offset_ - indexes_start;
  chunk_indexes_.push_back(std::move(index));
  ++stats_.chunk_count;
  chunk_records_.clear();
  chunk_message_index_.clear();
  if (std::fflush(file_) != 0) {
    failed_ = true;
    throw McapError("mcap: flush of " + path_ + " failed: " + std::strerror(errno));
  }
}

void Writer::close() {
  if (!file_) return;
  std::FILE* f = file_;
  struct Closer {  // the file is closed whatever happens below
    Writer* w;
    std::FILE* f;
    ~Closer() {
      std::fclose(f);
      w->file_ = nullptr;
    }
  } closer{this, f};
  if (failed_) throw McapError("mcap: " + path_ + " had a write error; it ends at its last complete chunk");
  flush_chunk();

  // Data section CRC 0 = "not available": chunks and the summary carry their own CRCs.
  std::vector<uint8_t> data_end;
  ByteWriter(data_end).u32(0);
  put_record(Opcode::kDataEnd, data_end);

  // Summary: one group per record kind, each remembered for its Summary Offset record.
  const uint64_t summary_start = offset_;
  std::vector<uint8_t> summary;
  ByteWriter sw(summary);
  struct Group {
    Opcode op;
    uint64_t start, length;
  };
  std::vector<Group> groups;
  auto record = [&](Opcode op, const std::vector<uint8_t>& body) {
    sw.u8(static_cast<uint8_t>(op));
    sw.u64(body.size());
    sw.raw(body.data(), body.size());
  };
  auto group = [&](Opcode op, auto&& emit) {
    const size_t before = summary.size();
    emit();
    if (summary.size() > before) groups.push_back({op, summary_start + before, summary.size() - before});
  };
  group(Opcode::kSchema, [&] {
    for (const Schema& s : schemas_) record(Opcode::kSchema, schema_body(s));
  });
  group(Opcode::kChannel, [&] {
    for (const Channel& c : channels_) record(Opcode::kChannel, channel_body(c));
  });
  group(Opcode::kStatistics, [&] {
    std::vector<uint8_t> b;
    ByteWriter w(b);
    w.u64(stats_.message_count);
    w.u16(static_cast<uint16_t>(schemas_.size()));
    w.u32(static_cast<uint32_t>(channels_.size()));
    w.u32(0);
    w.u32(0);
    w.u32(stats_.chunk_count);
    w.u64(stats_.message_start_time_ns);
    w.u64(stats_.message_end_time_ns);
    w.u16_u64_map(stats_.channel_message_counts);
    record(Opcode::kStatistics, b);
  });
  group(Opcode::kChunkIndex, [&] {
    for (const ChunkIndex& c : chunk_indexes_) {
      std::vector<uint8_t> b;
      ByteWriter w(b);
      w.u64(c.message_start_time_ns);
      w.u64(c.message_end_time_ns);
      w.u64(c.chunk_start_offset);
      w.u64(c.chunk_length);
      w.u16_u64_map(c.message_index_offsets);
      w.u64(c.message_index_length);
      w.string(c.compression);
      w.u64(c.compressed_size);
      w.u64(c.uncompressed_size);
      record(Opcode::kChunkIndex, b);
    }
  });
  const uint64_t summary_offset_start = summary_start + summary.size();
  for (const Group& g : groups) {
    std::vector<uint8_t> b;
    ByteWriter w(b);
    w.u8(static_cast<uint8_t>(g.op));
    w.u64(g.start);
    w.u64(g.length);
    record(Opcode::kSummaryOffset, b);
  }
  // Footer: the summary CRC covers the summary, the summary offsets and the footer up to the CRC.
  sw.u8(static_cast<uint8_t>(Opcode::kFooter));
  sw.u64(8 + 8 + 4);
  sw.u64(summary_start);
  sw.u64(summary_offset_start);
  sw.u32(crc32(summary.data(), summary.size()));
  sw.raw(kMagic, sizeof(kMagic));
  put(summary.data(), summary.size());
  if (std::fflush(f) != 0) {
    failed_ = true;
    throw McapError("mcap: flush of " + path_ + " failed: " + std::strerror(errno));
  }
}

}  // namespace agdds::mcap
