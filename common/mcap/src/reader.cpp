#include "agdds/mcap/reader.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <set>

#include "agdds/mcap/byte_codec.hpp"
#include "agdds/mcap/compression.hpp"
#include "agdds/mcap/crc32.hpp"

namespace agdds::mcap {
namespace {

constexpr uint64_t kRecordHead = 9;         // opcode + uint64 length
constexpr uint64_t kFooterRecord = 9 + 20;  // head + summary_start, summary_offset_start, crc

struct RecordView {
  Opcode op;
  const uint8_t* body;
  uint64_t length;
};

Schema parse_schema(const RecordView& r) {
  ByteReader br(r.body, r.length, "Schema record");
  Schema s;
  s.id = br.u16();
  s.name = br.string();
  s.encoding = br.string();
  s.data = br.bytes32();
  return s;
}

Channel parse_channel(const RecordView& r) {
  ByteReader br(r.body, r.length, "Channel record");
  Channel c;
  c.id = br.u16();
  c.schema_id = br.u16();
  c.topic = br.string();
  c.message_encoding = br.string();
  c.metadata = br.string_map();
  return c;
}

Message parse_message(const RecordView& r) {
  ByteReader br(r.body, r.length, "Message record");
  Message m;
  m.channel_id = br.u16();
  m.sequence = br.u32();
  m.log_time_ns = br.u64();
  m.publish_time_ns = br.u64();
  const size_t n = br.remaining();
  const uint8_t* p = br.take(n);
  m.data.assign(p, p + n);
  return m;
}

struct ChunkHeader {
  uint64_t start_ns, end_ns, uncompressed_size;
  uint32_t crc;
  std::string compression;
  const uint8_t* records;
  uint64_t records_size;
};

ChunkHeader parse_chunk(const RecordView& r) {
  ByteReader br(r.body, r.length, "Chunk record");
  ChunkHeader c;
  c.start_ns = br.u64();
  c.end_ns = br.u64();
  c.uncompressed_size = br.u64();
  c.crc = br.u32();
  c.compression = br.string();
  c.records_size = br.u64();
  c.records = br.take(c.records_size);
  return c;
}

std::vector<uint8_t> decode_chunk(const ChunkHeader& c, uint64_t offset) {
  std::vector<uint8_t> out =
      decompress(parse_compression(c.compression), c.records, c.records_size, c.uncompressed_size);
  if (c.crc != 0 && crc32(out.data(), out.size()) != c.crc)
    throw McapError("mcap: CRC mismatch in the chunk at byte " + std::to_string(offset) + " (corrupt data)");
  return out;
}

// Calls fn for each record in [data, data + size); a record running past the end throws.
template <class Fn>
void for_each_record(const uint8_t* data, size_t size, const std::string& where, Fn&& fn) {
  ByteReader br(data, size, where);
  while (br.remaining() > 0) {
    const uint64_t at = static_cast<uint64_t>(br.position() - data);
    const Opcode op = static_cast<Opcode>(br.u8());
    const uint64_t len = br.u64();
    const uint8_t* body = br.take(len);
    fn(RecordView{op, body, len}, at);
  }
}

}  // namespace

Reader::Reader(const std::string& path) : path_(path) {
  fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd_ < 0) throw McapError("mcap: cannot open " + path + ": " + std::strerror(errno));
  struct stat st{};
  if (fstat(fd_, &st) != 0) {
    ::close(fd_);
    throw McapError("mcap: cannot stat " + path + ": " + std::strerror(errno));
  }
  size_ = static_cast<uint64_t>(st.st_size);
  if (size_ < sizeof(kMagic)) {
    ::close(fd_);
    throw McapError("mcap: " + path + " is too short to be an MCAP file (" + std::to_string(size_) + " bytes)");
  }
  void* m = mmap(nullptr, size_, PROT_READ, MAP_PRIVATE, fd_, 0);
  if (m == MAP_FAILED) {
    ::close(fd_);
    throw McapError("mcap: cannot map " + path + ": " + std::strerror(errno));
  }
  data_ = static_cast<const uint8_t*>(m);
  try {
    if (std::memcmp(data_, kMagic, sizeof(kMagic)) != 0) throw McapError("mcap: " + path + " does not start with the MCAP magic");
    // The Header record follows the magic in every file, complete or not.
    if (size_ < sizeof(kMagic) + kRecordHead || data_[8] != static_cast<uint8_t>(Opcode::kHeader))
      throw McapError("mcap: " + path + " has no Header record after the magic");
    const bool ends_with_magic =
        size_ >= 2 * sizeof(kMagic) + kRecordHead + kFooterRecord &&
        std::memcmp(data_ + size_ - sizeof(kMagic), kMagic, sizeof(kMagic)) == 0 &&
        data_[size_ - sizeof(kMagic) - kFooterRecord] == static_cast<uint8_t>(Opcode::kFooter);
    if (ends_with_magic) read_summary();
    if (!has_summary_) scan_data_section();
  } catch (...) {
    munmap(const_cast<uint8_t*>(data_), size_);
    ::close(fd_);
    throw;
  }
}

Reader::~Reader() {
  munmap(const_cast<uint8_t*>(data_), size_);
  ::close(fd_);
}

void Reader::read_summary() {
  const uint64_t footer_at = size_ - sizeof(kMagic) - kFooterRecord;
  ByteReader fr(data_ + footer_at + kRecordHead, 20, "Footer record");
  const uint64_t summary_start = fr.u64();
  const uint64_t summary_offset_start = fr.u64();
  const uint32_t summary_crc = fr.u32();
  {
    ByteReader hr(data_ + 9 + 8, size_ - 17, "Header record");
    header_.profile = hr.string();
    header_.library = hr.string();
  }
  if (summary_start == 0) return;  // a valid file without summary: scan it
  if (summary_start < 8 || summary_start > footer_at || (summary_offset_start != 0 && (summary_offset_start < summary_start || summary_offset_start > footer_at)))
    throw McapError("mcap: " + path_ + " has a footer pointing outside the file (summary at " + std::to_string(summary_start) + ")");
  if (summary_crc != 0) {
    const uint64_t n = footer_at + kRecordHead + 16 - summary_start;
    if (crc32(data_ + summary_start, n) != summary_crc) throw McapError("mcap: summary CRC mismatch in " + path_ + " (corrupt summary)");
  }
  const uint64_t summary_end = summary_offset_start != 0 ? summary_offset_start : footer_at;
  bool have_stats = false;
  for_each_record(data_ + summary_start, summary_end - summary_start, "summary section", [&](const RecordView& r, uint64_t) {
    switch (r.op) {
      case Opcode::kSchema: {
        Schema s = parse_schema(r);
        schemas_[s.id] = std::move(s);
        break;
      }
      case Opcode::kChannel: {
        Channel c = parse_channel(r);
        channels_[c.id] = std::move(c);
        break;
      }
      case Opcode::kStatistics: {
        ByteReader br(r.body, r.length, "Statistics record");
        stats_.message_count = br.u64();
        stats_.schema_count = br.u16();
        stats_.channel_count = br.u32();
        stats_.attachment_count = br.u32();
        stats_.metadata_count = br.u32();
        stats_.chunk_count = br.u32();
        stats_.message_start_time_ns = br.u64();
        stats_.message_end_time_ns = br.u64();
        stats_.channel_message_counts = br.u16_u64_map();
        have_stats = true;
        break;
      }
      case Opcode::kChunkIndex: {
        ByteReader br(r.body, r.length, "ChunkIndex record");
        ChunkIndex c;
        c.message_start_time_ns = br.u64();
        c.message_end_time_ns = br.u64();
        c.chunk_start_offset = br.u64();
        c.chunk_length = br.u64();
        c.message_index_offsets = br.u16_u64_map();
        c.message_index_length = br.u64();
        c.compression = br.string();
        c.compressed_size = br.u64();
        c.uncompressed_size = br.u64();
        if (c.chunk_start_offset < 8 || c.chunk_length < kRecordHead || c.chunk_start_offset + c.chunk_length > summary_start)
          throw McapError("mcap: a chunk index of " + path_ + " points outside the data section");
        chunk_indexes_.push_back(std::move(c));
        break;
      }
      default:
        break;  // attachment/metadata indexes etc.: not used here
    }
  });
  if (!have_stats) {
    // Without statistics, count from the chunks the summary names.
    stats_ = Statistics{};
    bool first = true;
    for_each_message([&](const Message& m) {
      if (first) stats_.message_start_time_ns = stats_.message_end_time_ns = m.log_time_ns;
      first = false;
      ++stats_.message_count;
      ++stats_.channel_message_counts[m.channel_id];
      stats_.message_start_time_ns = std::min(stats_.message_start_time_ns, m.log_time_ns);
      stats_.message_end_time_ns = std::max(stats_.message_end_time_ns, m.log_time_ns);
    });
    stats_.chunk_count = static_cast<uint32_t>(chunk_indexes_.size());
    stats_.schema_count = static_cast<uint16_t>(schemas_.size());
    stats_.channel_count = static_cast<uint32_t>(channels_.size());
  }
  has_summary_ = true;
}

void Reader::scan_data_section() {
  schemas_.clear();
  channels_.clear();
  chunk_indexes_.clear();
  stats_ = Statistics{};
  uint64_t pos = sizeof(kMagic);
  bool first_message = true;
  bool data_end = false;
  auto count = [&](const Message& m) {
    if (first_message) stats_.message_start_time_ns = stats_.message_end_time_ns = m.log_time_ns;
    first_message = false;
    ++stats_.message_count;
    ++stats_.channel_message_counts[m.channel_id];
    stats_.message_start_time_ns = std::min(stats_.message_start_time_ns, m.log_time_ns);
    stats_.message_end_time_ns = std::max(stats_.message_end_time_ns, m.log_time_ns);
  };
  while (pos < size_ && !data_end) {
    if (size_ - pos < kRecordHead) break;
    ByteReader head(data_ + pos, kRecordHead, "record header");
    const Opcode op = static_cast<Opcode>(head.u8());
    const uint64_t len = head.u64();
    if (len > size_ - pos - kRecordHead) break;  // the record that was being written when the file ended
    const RecordView r{op, data_ + pos + kRecordHead, len};
    switch (op) {
      case Opcode::kHeader: {
        ByteReader br(r.body, r.length, "Header record");
        header_.profile = br.string();
        header_.library = br.string();
        break;
      }
      case Opcode::kSchema: {
        Schema s = parse_schema(r);
        schemas_[s.id] = std::move(s);
        break;
      }
      case Opcode::kChannel: {
        Channel c = parse_channel(r);
        channels_[c.id] = std::move(c);
        break;
      }
      case Opcode::kMessage:
        loose_message_offsets_.push_back(pos);
        count(parse_message(r));
        break;
      case Opcode::kChunk: {
        const ChunkHeader c = parse_chunk(r);
        const std::vector<uint8_t> records = decode_chunk(c, pos);
        for_each_record(records.data(), records.size(), "chunk at byte " + std::to_string(pos), [&](const RecordView& in, uint64_t) {
          if (in.op == Opcode::kSchema) {
            Schema s = parse_schema(in);
            schemas_[s.id] = std::move(s);
          } else if (in.op == Opcode::kChannel) {
            Channel ch = parse_channel(in);
            channels_[ch.id] = std::move(ch);
          } else if (in.op == Opcode::kMessage) {
            count(parse_message(in));
          }
        });
        ChunkIndex index;
        index.message_start_time_ns = c.start_ns;
        index.message_end_time_ns = c.end_ns;
        index.chunk_start_offset = pos;
        index.chunk_length = kRecordHead + len;
        index.compression = c.compression;
        index.compressed_size = c.records_size;
        index.uncompressed_size = c.uncompressed_size;
        chunk_indexes_.push_back(std::move(index));
        break;
      }
      case Opcode::kMessageIndex: {
        if (!chunk_indexes_.empty()) {
          ChunkIndex& last = chunk_indexes_.back();
          ByteReader br(r.body, r.length, "MessageIndex record");
          last.message_index_offsets[br.u16()] = pos;
          last.message_index_length = pos + kRecordHead + len - (last.chunk_start_offset + last.chunk_length);
        }
        break;
      }
      case Opcode::kDataEnd:
        data_end = true;
        break;
      default:
        break;
    }
    pos += kRecordHead + len;
  }
  stats_.chunk_count = static_cast<uint32_t>(chunk_indexes_.size());
  stats_.schema_count = static_cast<uint16_t>(schemas_.size());
  stats_.channel_count = static_cast<uint32_t>(channels_.size());
  if (!data_end) {
    const uint64_t good_end = chunk_indexes_.empty() ? pos : chunk_indexes_.back().chunk_start_offset + chunk_indexes_.back().chunk_length;
    recovery_note_ = "no summary (file incomplete, " + std::to_string(size_) + " bytes): recovered " +
                     std::to_string(chunk_indexes_.size()) + " complete chunks, data up to byte " +
                     std::to_string(std::max(pos, good_end));
  } else {
    recovery_note_ = "no summary section: data section scanned";
  }
}

std::vector<uint8_t> Reader::chunk_records(uint64_t chunk_offset) const {
  if (chunk_offset + kRecordHead > size_) throw McapError("mcap: chunk offset past the end of " + path_);
  ByteReader head(data_ + chunk_offset, kRecordHead, "chunk header");
  const Opcode op = static_cast<Opcode>(head.u8());
  const uint64_t len = head.u64();
  if (op != Opcode::kChunk) throw McapError("mcap: no Chunk record at byte " + std::to_string(chunk_offset) + " of " + path_);
  if (len > size_ - chunk_offset - kRecordHead) throw McapError("mcap: chunk at byte " + std::to_string(chunk_offset) + " runs past the end");
  return decode_chunk(parse_chunk(RecordView{op, data_ + chunk_offset + kRecordHead, len}), chunk_offset);
}

void Reader::for_each_message(const std::function<void(const Message&)>& fn) const {
  for (uint64_t off : loose_message_offsets_) {
    ByteReader head(data_ + off, kRecordHead, "message header");
    head.u8();
    const uint64_t len = head.u64();
    fn(parse_message(RecordView{Opcode::kMessage, data_ + off + kRecordHead, len}));
  }
  for (const ChunkIndex& ci : chunk_indexes_) {
    const std::vector<uint8_t> records = chunk_records(ci.chunk_start_offset);
    for_each_record(records.data(), records.size(), "chunk at byte " + std::to_string(ci.chunk_start_offset),
                    [&](const RecordView& r, uint64_t) {
                      if (r.op == Opcode::kMessage) fn(parse_message(r));
                    });
  }
}

uint64_t Reader::verify_message_indexes() const {
  uint64_t checked = 0;
  for (const ChunkIndex& ci : chunk_indexes_) {
    const std::string where = "chunk at byte " + std::to_string(ci.chunk_start_offset);
    const std::vector<uint8_t> records = chunk_records(ci.chunk_start_offset);
    std::set<uint64_t> message_offsets;
    for_each_record(records.data(), records.size(), where, [&](const RecordView& r, uint64_t at) {
      if (r.op == Opcode::kMessage) message_offsets.insert(at);
    });
    std::set<uint64_t> indexed;
    for (const auto& [channel, off] : ci.message_index_offsets) {
      if (off + kRecordHead > size_) throw McapError("mcap: message index of " + where + " lies past the end");
      ByteReader head(data_ + off, kRecordHead, "message index header");
      if (static_cast<Opcode>(head.u8()) != Opcode::kMessageIndex) throw McapError("mcap: no MessageIndex record at byte " + std::to_string(off));
      const uint64_t len = head.u64();
      if (len > size_ - off - kRecordHead) throw McapError("mcap: MessageIndex at byte " + std::to_string(off) + " runs past the end");
      ByteReader br(data_ + off + kRecordHead, len, "MessageIndex record");
      if (br.u16() != channel) throw McapError("mcap: MessageIndex at byte " + std::to_string(off) + " is for another channel");
      const uint32_t n = br.u32();
      ByteReader entries(br.take(n), n, "MessageIndex entries");
      while (entries.remaining() > 0) {
        const uint64_t t = entries.u64();
        const uint64_t at = entries.u64();
        if (!message_offsets.count(at)) throw McapError("mcap: MessageIndex entry points at no message (" + where + ", offset " + std::to_string(at) + ")");
        ByteReader mr(records.data() + at, records.size() - at, "indexed message");
        mr.u8();
        const uint64_t mlen = mr.u64();
        const Message m = parse_message(RecordView{Opcode::kMessage, mr.take(mlen), mlen});
        if (m.channel_id != channel || m.log_time_ns != t) throw McapError("mcap: MessageIndex entry disagrees with its message (" + where + ")");
        indexed.insert(at);
        ++checked;
      }
    }
    if (indexed.size() != message_offsets.size())
      throw McapError("mcap: " + where + " has " + std::to_string(message_offsets.size()) + " messages but " +
                      std::to_string(indexed.size()) + " index entries");
  }
  return checked;
}

}  // namespace agdds::mcap
