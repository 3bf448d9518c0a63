// MCAP writer and reader: what is written comes back (schemas, channels with metadata, messages
// with log and publish times), with and without compression; a truncated file is readable up to
// its last complete chunk; corrupt data gives a clear error.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "agdds/mcap/reader.hpp"
#include "agdds/mcap/writer.hpp"

namespace agdds::mcap {
namespace {

namespace fs = std::filesystem;

std::string temp_path(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("agdds_mcap_test_" + std::to_string(getpid()));
  fs::create_directories(dir);
  return (dir / name).string();
}

std::vector<uint8_t> bytes(const std::string& s) { return {s.begin(), s.end()}; }

std::vector<uint8_t> payload(uint32_t seq, size_t size) {
  std::vector<uint8_t> p(size);
  for (size_t i = 0; i < size; ++i) p[i] = static_cast<uint8_t>(seq * 31 + i);
  return p;
}

// Two channels on two schemas, `n` messages alternating between them, small chunks so the file
// has many.
void write_sample_file(const std::string& path, Compression c, int n, uint64_t chunk_size, bool close = true) {
  WriterOptions o;
  o.profile = "agdds";
  o.compression = c;
  o.chunk_size_bytes = chunk_size;
  Writer w(path, o);
  const uint16_t s1 = w.add_schema("agdds::msg::BenchSample", "omgidl", bytes("struct BenchSample { uint64 seq; };"));
  const uint16_t s2 = w.add_schema("agdds::msg::BenchEcho", "omgidl", bytes("struct BenchEcho { uint64 seq; };"));
  const uint16_t c1 = w.add_channel(s1, "bench/ping", "cdr", {{"qos", "large"}});
  const uint16_t c2 = w.add_channel(s2, "bench/echo", "cdr", {{"qos", "event"}, {"x", ""}});
  for (int i = 0; i < n; ++i) {
    const uint32_t seq = static_cast<uint32_t>(i);
    const std::vector<uint8_t> p = payload(seq, 100 + (i % 7) * 50);
    w.write(i % 2 ? c2 : c1, seq, 1000000000ull + 1000ull * i, 999000000ull + 1000ull * i, p.data(), p.size());
  }
  if (close) w.close();
  else w.flush_chunk();  // leaves the file without summary, as a killed recorder would
}

void expect_sample_content(const Reader& r, int n) {
  ASSERT_EQ(r.schemas().size(), 2u);
  EXPECT_EQ(r.schemas().at(1).name, "agdds::msg::BenchSample");
  EXPECT_EQ(r.schemas().at(1).encoding, "omgidl");
  EXPECT_EQ(r.schemas().at(2).data, bytes("struct BenchEcho { uint64 seq; };"));
  ASSERT_EQ(r.channels().size(), 2u);
  EXPECT_EQ(r.channels().at(0).topic, "bench/ping");
  EXPECT_EQ(r.channels().at(0).schema_id, 1);
  EXPECT_EQ(r.channels().at(0).message_encoding, "cdr");
  EXPECT_EQ(r.channels().at(1).metadata, (std::map<std::string, std::string>{{"qos", "event"}, {"x", ""}}));
  EXPECT_EQ(r.statistics().message_count, static_cast<uint64_t>(n));
  int i = 0;
  r.for_each_message([&](const Message& m) {
    EXPECT_EQ(m.sequence, static_cast<uint32_t>(i));
    EXPECT_EQ(m.channel_id, i % 2);
    EXPECT_EQ(m.log_time_ns, 1000000000ull + 1000ull * i);
    EXPECT_EQ(m.publish_time_ns, 999000000ull + 1000ull * i);
    EXPECT_EQ(m.data, payload(m.sequence, 100 + (i % 7) * 50));
    ++i;
  });
  EXPECT_EQ(i, n);
  EXPECT_EQ(r.verify_message_indexes(), static_cast<uint64_t>(n));
}

class RoundTrip : public ::testing::TestWithParam<Compression> {};

TEST_P(RoundTrip, GivesBackSchemasChannelsAndMessagesWithBothTimes) {
  const std::string path = temp_path("round_trip_" + compression_name(GetParam()) + ".mcap");
  write_sample_file(path, GetParam(), 200, 4096);
  Reader r(path);
  EXPECT_TRUE(r.has_summary());
  EXPECT_TRUE(r.recovery_note().empty());
  EXPECT_EQ(r.header().profile, "agdds");
  EXPECT_EQ(r.header().library, "agdds_mcap");
  expect_sample_content(r, 200);
  const Statistics& s = r.statistics();
  EXPECT_EQ(s.message_start_time_ns, 1000000000ull);
  EXPECT_EQ(s.message_end_time_ns, 1000000000ull + 199000ull);
  EXPECT_EQ(s.channel_message_counts.at(0), 100u);
  EXPECT_EQ(s.channel_message_counts.at(1), 100u);
  EXPECT_EQ(s.schema_count, 2);
  EXPECT_EQ(s.channel_count, 2u);
  EXPECT_GT(s.chunk_count, 5u);
  EXPECT_EQ(r.chunk_indexes().size(), s.chunk_count);
  for (const ChunkIndex& c : r.chunk_indexes()) EXPECT_EQ(c.compression, compression_name(GetParam()));
}

INSTANTIATE_TEST_SUITE_P(Compressions, RoundTrip, ::testing::Values(Compression::kNone, Compression::kZstd, Compression::kLz4),
                         [](const auto& info) { return info.param == Compression::kNone ? std::string("none") : compression_name(info.param); });

TEST(McapFile, CompressionShrinksRepetitiveData) {
  const std::string plain = temp_path("plain.mcap"), packed = temp_path("packed.mcap");
  write_sample_file(plain, Compression::kNone, 400, 1 << 20);
  write_sample_file(packed, Compression::kZstd, 400, 1 << 20);
  EXPECT_LT(fs::file_size(packed) * 2, fs::file_size(plain));
}

TEST(McapFile, EmptyRecordingHasSummaryAndNoMessages) {
  const std::string path = temp_path("empty.mcap");
  {
    Writer w(path);
    w.add_channel(0, "t", "cdr");
  }
  Reader r(path);
  EXPECT_TRUE(r.has_summary());
  EXPECT_EQ(r.statistics().message_count, 0u);
  EXPECT_EQ(r.channels().size(), 1u);
}

// Cutting the file anywhere inside the last chunk loses that chunk only.
TEST(McapFile, TruncatedFileIsReadUpToItsLastCompleteChunk) {
  for (Compression c : {Compression::kNone, Compression::kZstd}) {
    const std::string path = temp_path("truncated.mcap");
    write_sample_file(path, c, 100, 2000);
    std::vector<ChunkIndex> chunks;
    {
      Reader full(path);
      chunks = full.chunk_indexes();
    }
    ASSERT_GE(chunks.size(), 3u);
    // Count the messages in all chunks but the last, then cut in the middle of the last chunk.
    const ChunkIndex& last = chunks.back();
    const uint64_t cut = last.chunk_start_offset + last.chunk_length / 2;
    fs::resize_file(path, cut);
    Reader r(path);
    EXPECT_FALSE(r.has_summary());
    EXPECT_NE(r.recovery_note().find("incomplete"), std::string::npos) << r.recovery_note();
    EXPECT_EQ(r.chunk_indexes().size(), chunks.size() - 1);
    EXPECT_EQ(r.schemas().size(), 2u);
    EXPECT_EQ(r.channels().size(), 2u);
    uint64_t expected = 0;
    int i = 0;
    r.for_each_message([&](const Message& m) {
      EXPECT_EQ(m.sequence, static_cast<uint32_t>(i++));
      ++expected;
    });
    EXPECT_EQ(r.statistics().message_count, expected);
    EXPECT_GT(expected, 50u);
    EXPECT_LT(expected, 100u);
    EXPECT_EQ(r.verify_message_indexes(), expected);
  }
}

TEST(McapFile, FileWithoutSummaryFromAnUnclosedWriterIsScanned) {
  const std::string path = temp_path("unclosed.mcap");
  {
    // A writer whose process dies: the chunk is flushed, close() never runs. Emulated by copying
    // the file before the writer's destructor closes it.
    WriterOptions o;
    o.chunk_size_bytes = 1000;
    Writer w(path, o);
    const uint16_t ch = w.add_channel(0, "t", "cdr");
    const std::vector<uint8_t> p = payload(1, 300);
    for (uint32_t i = 0; i < 10; ++i) w.write(ch, i, i, i, p.data(), p.size());
    w.flush_chunk();
    fs::copy_file(path, path + ".killed", fs::copy_options::overwrite_existing);
  }
  Reader r(path + ".killed");
  EXPECT_FALSE(r.has_summary());
  EXPECT_EQ(r.statistics().message_count, 10u);
  EXPECT_EQ(r.verify_message_indexes(), 10u);
}

TEST(McapFile, CorruptChunkGivesACrcError) {
  const std::string path = temp_path("corrupt.mcap");
  write_sample_file(path, Compression::kNone, 20, 1 << 20);
  uint64_t at = 0;
  {
    Reader r(path);
    ASSERT_EQ(r.chunk_indexes().size(), 1u);
    at = r.chunk_indexes()[0].chunk_start_offset + r.chunk_indexes()[0].chunk_length - 10;  // inside a message payload
  }
  {
    std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(at));
    f.put('\x5a');
  }
  Reader r(path);  // the summary is intact
  try {
    r.for_each_message([](const Message&) {});
    FAIL() << "no error for a corrupt chunk";
  } catch (const McapError& e) {
    EXPECT_NE(std::string(e.what()).find("CRC mismatch"), std::string::npos) << e.what();
  }
}

TEST(McapFile, CorruptSummaryGivesACrcError) {
  const std::string path = temp_path("corrupt_summary.mcap");
  write_sample_file(path, Compression::kNone, 20, 1 << 20);
  const uint64_t size = fs::file_size(path);
  {
    std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(size - 8 - 29 - 20));  // inside the summary offsets
    f.put('\x01');
  }
  EXPECT_THROW(Reader r(path), McapError);
}

TEST(McapFile, NonMcapAndTinyFilesGiveClearErrors) {
  const std::string path = temp_path("not.mcap");
  {
    std::ofstream f(path, std::ios::binary);
    f << "hello, this is not an mcap file at all";
  }
  try {
    Reader r(path);
    FAIL();
  } catch (const McapError& e) {
    EXPECT_NE(std::string(e.what()).find("magic"), std::string::npos) << e.what();
  }
  fs::resize_file(path, 3);
  EXPECT_THROW(Reader r(path), McapError);
  EXPECT_THROW(Reader r(temp_path("does_not_exist.mcap")), McapError);
}

// Every prefix of a file must either read (up to its complete records) or throw McapError.
TEST(McapFile, EveryPrefixReadsOrFailsCleanly) {
  const std::string path = temp_path("prefix_src.mcap");
  write_sample_file(path, Compression::kZstd, 30, 800);
  std::vector<char> all(fs::file_size(path));
  {
    std::ifstream f(path, std::ios::binary);
    f.read(all.data(), static_cast<std::streamsize>(all.size()));
  }
  const std::string cut_path = temp_path("prefix.mcap");
  uint64_t previous = 0;
  for (size_t n = 0; n <= all.size(); n += 7) {
    {
      std::ofstream f(cut_path, std::ios::binary | std::ios::trunc);
      f.write(all.data(), static_cast<std::streamsize>(n));
    }
    try {
      Reader r(cut_path);
      uint64_t count = 0;
      r.for_each_message([&](const Message&) { ++count; });
      EXPECT_GE(count, previous) << "prefix " << n;  // a longer prefix never holds fewer messages
      previous = count;
    } catch (const McapError&) {
      EXPECT_LT(n, 30u) << "only a prefix too short for magic and header may fail";
    }
  }
  EXPECT_EQ(previous, 30u);
}

TEST(McapWriter, RejectsUnknownChannelsAndSchemas) {
  Writer w(temp_path("reject.mcap"));
  uint8_t b = 0;
  EXPECT_THROW(w.write(0, 0, 0, 0, &b, 1), McapError);
  EXPECT_THROW(w.add_channel(3, "t", "cdr"), McapError);
  EXPECT_THROW(parse_compression("gzip"), McapError);
}

}  // namespace
}  // namespace agdds::mcap
