#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <random>

#include "harc/bag/mcap_reader.hpp"
#include "harc/bag/mcap_writer.hpp"

namespace harc::bag {
namespace {

using ::testing::HasSubstr;

struct Written {
  uint16_t channel;
  uint64_t log_time;
  std::vector<uint8_t> data;
};

class McapTest : public ::testing::Test {
 protected:
  std::string path(const std::string& name) {
    return ::testing::TempDir() + "/harc_mcap_" + std::to_string(getpid()) + "_" + name;
  }
  // Writes two channels with varied payloads; returns what was written in order.
  std::vector<Written> write_sample(const std::string& file, std::size_t chunk_size, int n) {
    WriterOptions o;
    o.chunk_size = chunk_size;
    McapWriter w(file, o);
    const auto s1 = w.add_schema("std_msgs/msg/String", "ros2idl", "module std_msgs { };");
    const auto c1 =
        w.add_channel(s1, "/chatter", "cdr", {{"offered_qos_profiles", "- reliability: 1"}});
    const auto s2 = w.add_schema("harc_msgs/msg/WheelState", "ros2idl", "struct WheelState {};");
    const auto c2 = w.add_channel(s2, "/walker/wheels/state", "cdr");
    std::vector<Written> out;
    std::mt19937 rng(7);
    for (int i = 0; i < n; ++i) {
      const uint16_t ch = (i % 3 == 0) ? c2 : c1;
      std::vector<uint8_t> d(4 + rng() % 300);
      for (auto& b : d) b = static_cast<uint8_t>(rng());
      const uint64_t t = 1'000'000'000ull + static_cast<uint64_t>(i) * 1'000'000ull;
      w.write(ch, t, t - 5, d.data(), d.size(), static_cast<uint32_t>(i));
      out.push_back({ch, t, d});
    }
    w.close();
    return out;
  }
  static std::vector<Written> read_all(McapReader& r) {
    std::vector<Written> got;
    r.read_messages([&](const MessageView& m) {
      got.push_back({m.channel->id, m.log_time, std::vector<uint8_t>(m.data, m.data + m.size)});
      return true;
    });
    return got;
  }
  static std::vector<uint8_t> bytes_of(const std::string& file) {
    std::ifstream in(file, std::ios::binary);
    return std::vector<uint8_t>(std::istreambuf_iterator<char>(in), {});
  }
  static void write_bytes(const std::string& file, const std::vector<uint8_t>& b, std::size_t n) {
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(n));
  }
};

TEST_F(McapTest, RoundTripThroughTheSummary) {
  const auto f = path("rt.mcap");
  const auto written = write_sample(f, 4096, 200);
  McapReader r(f);
  const auto& s = r.summary();
  EXPECT_TRUE(s.from_summary);
  EXPECT_EQ(s.profile, "ros2");
  EXPECT_EQ(s.statistics.message_count, 200u);
  EXPECT_EQ(s.statistics.channel_message_counts.at(1), 67u);  // i % 3 == 0
  EXPECT_EQ(s.statistics.channel_message_counts.at(0), 133u);
  EXPECT_EQ(s.statistics.message_start_time, 1'000'000'000u);
  EXPECT_EQ(s.statistics.message_end_time, 1'000'000'000u + 199'000'000u);
  EXPECT_GT(s.statistics.chunk_count, 3u);  // 4 KiB chunks: several
  EXPECT_EQ(s.chunks.size(), s.statistics.chunk_count);
  ASSERT_EQ(s.channels.size(), 2u);
  EXPECT_EQ(s.channels.at(0).topic, "/chatter");
  EXPECT_EQ(s.channels.at(0).metadata.at("offered_qos_profiles"), "- reliability: 1");
  EXPECT_EQ(s.schemas.at(s.channels.at(1).schema_id).name, "harc_msgs/msg/WheelState");
  const auto got = read_all(r);
  ASSERT_EQ(got.size(), written.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].channel, written[i].channel);
    EXPECT_EQ(got[i].log_time, written[i].log_time);
    EXPECT_EQ(got[i].data, written[i].data);
  }
  EXPECT_EQ(r.problem(), "");
}

TEST_F(McapTest, ChunkIndexPointsAtChunksAndMessageIndexes) {
  const auto f = path("idx.mcap");
  write_sample(f, 2048, 50);
  const auto b = bytes_of(f);
  McapReader r(f);
  for (const auto& c : r.summary().chunks) {
    ASSERT_LT(c.chunk_start_offset, b.size());
    EXPECT_EQ(b[c.chunk_start_offset], static_cast<uint8_t>(Op::kChunk));
    for (const auto& [ch, off] : c.message_index_offsets) {
      ASSERT_LT(off, b.size());
      EXPECT_EQ(b[off], static_cast<uint8_t>(Op::kMessageIndex));
    }
    EXPECT_EQ(c.chunk_start_offset + c.chunk_length, c.message_index_offsets.begin()->second);
  }
}

TEST_F(McapTest, EveryTruncationReadsAnIntactPrefixAndSaysWhereItStops) {
  const auto f = path("full.mcap");
  const auto written = write_sample(f, 1500, 60);
  const auto b = bytes_of(f);
  const auto cut = path("cut.mcap");
  std::size_t last_count = 0;
  for (std::size_t n = 8; n < b.size(); n += 37) {
    write_bytes(cut, b, n);
    McapReader r(cut);
    const auto& s = r.summary();
    EXPECT_FALSE(s.from_summary) << n;
    const auto got = read_all(r);
    EXPECT_EQ(got.size(), s.statistics.message_count) << n;
    ASSERT_LE(got.size(), written.size());
    for (std::size_t i = 0; i < got.size(); ++i) ASSERT_EQ(got[i].data, written[i].data) << n;
    EXPECT_GE(got.size(), last_count) << "a longer file never yields fewer messages";
    last_count = got.size();
    const bool before_data_end = n < b.size() - 200;  // the summary is well over 200 bytes
    if (before_data_end && got.size() < written.size()) {
      EXPECT_THAT(r.problem(), HasSubstr("byte")) << n;
    }
  }
  EXPECT_EQ(last_count, written.size());
}

TEST_F(McapTest, PartialChunkMessagesAreRecovered) {
  const auto f = path("one_chunk.mcap");
  const auto written = write_sample(f, 1 << 20, 30);  // one chunk holds everything
  const auto b = bytes_of(f);
  McapReader full(f);
  const auto chunk = full.summary().chunks.at(0);
  const auto cut = path("one_chunk_cut.mcap");
  write_bytes(cut, b, chunk.chunk_start_offset + chunk.chunk_length / 2);
  McapReader r(cut);
  const auto got = read_all(r);
  EXPECT_GT(got.size(), 5u);
  EXPECT_LT(got.size(), 30u);
  EXPECT_THAT(r.problem(),
              HasSubstr("inside the chunk at byte " + std::to_string(chunk.chunk_start_offset)));
  EXPECT_THAT(r.problem(), HasSubstr("recovered " + std::to_string(got.size()) + " messages"));
}

TEST_F(McapTest, CorruptChunkIsSkippedByItsCrc) {
  const auto f = path("crc.mcap");
  write_sample(f, 1500, 60);
  auto b = bytes_of(f);
  McapReader full(f);
  const auto chunk = full.summary().chunks.at(1);
  const auto total = full.summary().statistics.message_count;
  b[chunk.chunk_start_offset + chunk.chunk_length - 3] ^= 0xff;  // inside a message payload
  // Break the footer too so the reader must scan.
  b[b.size() - 9] ^= 0xff;
  const auto bad = path("crc_bad.mcap");
  write_bytes(bad, b, b.size());
  McapReader r(bad);
  const auto got = read_all(r);
  EXPECT_LT(got.size(), total);
  EXPECT_THAT(r.problem(), HasSubstr("fails its CRC"));
}

// Byte surgery on the first chunk: its CRC zeroed (0 = not checked, as the spec allows),
// and the `k`th message record inside it made to name channel 999, which does not exist.
void corrupt_message(std::vector<uint8_t>& b, uint64_t chunk_start, int k) {
  const auto u64 = [&](std::size_t at) {
    uint64_t v = 0;
    for (int i = 7; i >= 0; --i) v = v << 8 | b[at + static_cast<std::size_t>(i)];
    return v;
  };
  const std::size_t body = chunk_start + 9;
  for (std::size_t i = 24; i < 28; ++i) b[body + i] = 0;  // uncompressed_crc
  ASSERT_EQ(u64(body + 28) & 0xffffffffu, 0u);            // compression "" (u32 length 0) ...
  std::size_t at = body + 32 + 8;  // ... then records_length, then the records
  const std::size_t end = at + u64(body + 32);
  int seen = 0;
  while (at < end) {
    const uint64_t len = u64(at + 1);
    if (b[at] == static_cast<uint8_t>(Op::kMessage) && seen++ == k) {
      b[at + 9] = 999 & 0xff;
      b[at + 10] = 999 >> 8;
      return;
    }
    at += 9 + len;
  }
  FAIL() << "no message " << k << " in the chunk";
}

TEST_F(McapTest, ABadMessageInAChunkIsSkippedAndTheRestRead) {
  const auto f = path("badmsg_src.mcap");
  const auto written = write_sample(f, 1 << 20, 60);  // one chunk
  auto b = bytes_of(f);
  McapReader full(f);
  corrupt_message(b, full.summary().chunks.at(0).chunk_start_offset, 2);
  const auto bad = path("badmsg.mcap");
  write_bytes(bad, b, b.size());
  McapReader r(bad);
  const auto got = read_all(r);
  ASSERT_EQ(got.size(), 59u);  // before: reading stopped at the bad one (2 of 60)
  EXPECT_EQ(got[2].data, written[3].data);
  EXPECT_EQ(got.back().data, written.back().data);
  EXPECT_THAT(r.problem(), HasSubstr("unknown channel 999"));
  EXPECT_THAT(r.problem(), HasSubstr("skipped it"));
  EXPECT_EQ(r.summary().problems, 1u);
}

TEST_F(McapTest, AFifoIsRefusedWithoutBlocking) {
  const auto fifo = path("fifo.mcap");
  ::unlink(fifo.c_str());
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  try {
    McapReader r(fifo);  // before: blocked in open() until a writer came
    ADD_FAILURE() << "a FIFO was opened";
  } catch (const BagError& e) {
    EXPECT_THAT(e.what(), HasSubstr("not a regular file"));
  }
  ::unlink(fifo.c_str());
  EXPECT_THROW(McapReader(::testing::TempDir()), BagError);  // a directory
}

TEST_F(McapTest, RandomGarbageNeverCrashes) {
  const auto f = path("fuzz_src.mcap");
  write_sample(f, 800, 40);
  const auto orig = bytes_of(f);
  std::mt19937 rng(3);
  const auto bad = path("fuzz.mcap");
  for (int round = 0; round < 200; ++round) {
    auto b = orig;
    for (int k = 0; k < 4; ++k) b[8 + rng() % (b.size() - 8)] = static_cast<uint8_t>(rng());
    write_bytes(bad, b, b.size());
    McapReader r(bad);
    r.summary();
    read_all(r);  // must return, whatever it finds
  }
}

TEST_F(McapTest, NotAnMcapFileIsRejected) {
  const auto f = path("not.mcap");
  std::ofstream(f) << "this is not a bag";
  try {
    McapReader r(f);
    FAIL();
  } catch (const BagError& e) {
    EXPECT_THAT(e.what(), HasSubstr("not an MCAP file"));
  }
  EXPECT_THROW(McapReader(path("missing.mcap")), BagError);
}

TEST_F(McapTest, WriterRejectsUnknownChannelAndSchema) {
  McapWriter w(path("w.mcap"));
  EXPECT_THROW(w.add_channel(3, "/x", "cdr"), BagError);
  const uint8_t d[1] = {0};
  EXPECT_THROW(w.write(0, 1, 1, d, 1), BagError);
}

TEST_F(McapTest, UnclosedFileKeepsFlushedChunks) {
  const auto f = path("open.mcap");
  const auto copy = path("open_copy.mcap");
  WriterOptions o;
  o.chunk_size = 512;
  McapWriter w(f, o);
  const auto c = w.add_channel(0, "/x", "cdr");
  std::vector<uint8_t> d(100, 1);
  for (int i = 0; i < 20; ++i) w.write(c, static_cast<uint64_t>(i), 0, d.data(), d.size());
  // Simulate a crash: copy the file as the OS has it now.
  const auto b = bytes_of(f);
  write_bytes(copy, b, b.size());
  McapReader r(copy);
  const auto n = read_all(r).size();
  EXPECT_GE(n, 15u);  // all but the open chunk (at most 512 bytes ≈ 4 messages)
  EXPECT_THAT(r.problem(), HasSubstr("not closed"));
  w.close();
}

// rosbag2's zstd_fast / zstd_small presets write zstd chunks; harc reads them (and can write
// them, which is how this test makes one).
TEST_F(McapTest, ZstdChunksRoundTrip) {
  const auto f = path("zstd.mcap");
  WriterOptions o;
  o.chunk_size = 8192;
  o.compression = "zstd";
  std::vector<std::vector<uint8_t>> written;
  {
    McapWriter w(f, o);
    const auto c = w.add_channel(w.add_schema("std_msgs/msg/String", "ros2msg", "string data\n"),
                                 "/chatter", "cdr");
    for (int i = 0; i < 300; ++i) {
      std::vector<uint8_t> d(40 + i % 50, static_cast<uint8_t>(i));  // compressible
      w.write(c, 1000 + static_cast<uint64_t>(i), 1000 + static_cast<uint64_t>(i), d.data(),
              d.size());
      written.push_back(d);
    }
    w.close();
  }
  McapReader r(f);
  ASSERT_FALSE(r.summary().chunks.empty());
  for (const auto& c : r.summary().chunks) {
    EXPECT_EQ(c.compression, "zstd");
    EXPECT_LT(c.compressed_size, c.uncompressed_size);
  }
  std::vector<std::vector<uint8_t>> got;
  r.read_messages([&](const MessageView& m) {
    got.emplace_back(m.data, m.data + m.size);
    return true;
  });
  EXPECT_EQ(got, written);
  EXPECT_EQ(r.problem(), "");
}

TEST_F(McapTest, DamagedZstdChunkIsReportedAndSkipped) {
  const auto f = path("zstd_bad.mcap");
  WriterOptions o;
  o.compression = "zstd";
  {
    McapWriter w(f, o);
    const auto c = w.add_channel(0, "/chatter", "cdr");
    std::vector<uint8_t> d(500, 7);
    w.write(c, 1, 1, d.data(), d.size());
    w.close();
  }
  auto b = bytes_of(f);
  McapReader probe(f);
  ASSERT_EQ(probe.summary().chunks.size(), 1u);
  const auto& ci = probe.summary().chunks[0];
  // The zstd frame ends the chunk record: break its magic number.
  const std::size_t frame_end = static_cast<std::size_t>(ci.chunk_start_offset + ci.chunk_length);
  const std::size_t frame = frame_end - static_cast<std::size_t>(ci.compressed_size);
  for (std::size_t i = frame; i < frame + 4; ++i) b[i] ^= 0x5a;
  const auto bad = path("zstd_bad2.mcap");
  write_bytes(bad, b, b.size());
  McapReader r(bad);
  std::size_t n = 0;
  r.read_messages([&](const MessageView&) { return ++n, true; });
  EXPECT_EQ(n, 0u);
  EXPECT_THAT(r.problem(), HasSubstr("zstd"));
}

}  // namespace
}  // namespace harc::bag
