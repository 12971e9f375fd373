// The MCAP writer and reader: a round trip of schemas, channels and messages (chunked and not), and
// corrupt files that the reader refuses with a one-line error naming the offset.
#include "holoplan/mcap/reader.hpp"
#include "holoplan/mcap/writer.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <random>
#include <string>

namespace {
namespace mc = holoplan::mcap;

// A file with two schemas, three channels and `messages` messages spread over them.
std::string sample_file(bool chunked, int messages, std::size_t chunk_size = 1 << 20) {
  mc::WriterOptions options;
  options.chunked = chunked;
  options.chunk_size = chunk_size;
  mc::Writer w(options);
  const auto pose = w.add_schema("foxglove.PoseInFrame", "jsonschema", R"({"type":"object"})");
  const auto grid = w.add_schema("foxglove.Grid", "jsonschema", R"({"type":"object","title":"grid"})");
  const auto a = w.add_channel(pose, "/pose", "json", {{"frame", "map"}});
  const auto b = w.add_channel(grid, "/map", "json");
  const auto c = w.add_channel(0, "/raw", "json");
  for (int i = 0; i < messages; ++i) {
    const auto channel = i % 3 == 0 ? a : i % 3 == 1 ? b : c;
    w.add_message(channel, 1000000000ull + 10000000ull * i, "{\"i\":" + std::to_string(i) + "}");
  }
  return w.finish();
}

std::uint64_t read_u64(const std::string& s, std::size_t at) {
  std::uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v |= static_cast<std::uint64_t>(static_cast<unsigned char>(s[at + i])) << (8 * i);
  return v;
}
void write_u64(std::string& s, std::size_t at, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) s[at + i] = static_cast<char>((v >> (8 * i)) & 0xFF);
}

// Offset of the first top-level record with opcode `op` (walking the records from the header).
std::size_t find_record(const std::string& s, mc::Opcode op) {
  std::size_t pos = 8;
  while (pos + 9 <= s.size()) {
    if (static_cast<std::uint8_t>(s[pos]) == static_cast<std::uint8_t>(op)) return pos;
    pos += 9 + read_u64(s, pos + 1);
  }
  return std::string::npos;
}

std::string error_of(const std::string& bytes) {
  try {
    mc::read_mcap(bytes);
  } catch (const mc::McapError& e) {
    return e.what();
  }
  return "";
}

TEST(McapFormat, RoundTripChunked) {
  const std::string bytes = sample_file(true, 30);
  const mc::McapFile f = mc::read_mcap(bytes);
  EXPECT_EQ(f.library, "holoplan");
  ASSERT_EQ(f.schemas.size(), 2u);
  EXPECT_EQ(f.schemas.at(1).name, "foxglove.PoseInFrame");
  EXPECT_EQ(f.schemas.at(2).data, R"({"type":"object","title":"grid"})");
  ASSERT_EQ(f.channels.size(), 3u);
  EXPECT_EQ(f.channel("/pose")->metadata.at("frame"), "map");
  EXPECT_EQ(f.channel("/raw")->schema_id, 0);
  ASSERT_EQ(f.messages.size(), 30u);
  EXPECT_EQ(f.messages[4].data, "{\"i\":4}");
  EXPECT_EQ(f.messages[4].log_time, 1040000000ull);
  EXPECT_EQ(f.messages[4].sequence, 1u);  // the second message on /map
  EXPECT_EQ(f.messages_on("/pose").size(), 10u);
  ASSERT_TRUE(f.statistics.has_value());
  EXPECT_EQ(f.statistics->message_count, 30u);
  EXPECT_EQ(f.statistics->channel_message_counts.at(1), 10u);
  EXPECT_EQ(f.statistics->message_start_time, 1000000000ull);
  EXPECT_EQ(f.statistics->message_end_time, 1290000000ull);
  EXPECT_EQ(f.chunk_count, 1u);
  EXPECT_EQ(f.chunk_index_count, 1u);
  EXPECT_EQ(f.record_counts.at(mc::Opcode::MessageIndex), 3u);
  EXPECT_EQ(f.record_counts.at(mc::Opcode::Schema), 4u);  // in the chunk and in the summary
  EXPECT_EQ(f.record_counts.at(mc::Opcode::SummaryOffset), 4u);  // schemas, channels, chunk indexes, statistics
  EXPECT_TRUE(f.data_crc_checked);
  EXPECT_TRUE(f.summary_crc_checked);
}

TEST(McapFormat, RoundTripManySmallChunks) {
  const mc::McapFile f = mc::read_mcap(sample_file(true, 200, 256));
  EXPECT_EQ(f.messages.size(), 200u);
  EXPECT_GT(f.chunk_count, 10u);
  EXPECT_EQ(f.chunk_index_count, f.chunk_count);
  EXPECT_EQ(f.statistics->chunk_count, f.chunk_count);
}

TEST(McapFormat, RoundTripUnchunked) {
  const mc::McapFile f = mc::read_mcap(sample_file(false, 7));
  EXPECT_EQ(f.messages.size(), 7u);
  EXPECT_EQ(f.chunk_count, 0u);
  EXPECT_EQ(f.record_counts.count(mc::Opcode::Chunk), 0u);
  EXPECT_EQ(f.statistics->message_count, 7u);
}

TEST(McapFormat, EmptyFileIsValid) {
  mc::Writer w;
  const mc::McapFile f = mc::read_mcap(w.finish());
  EXPECT_TRUE(f.messages.empty());
  EXPECT_EQ(f.statistics->message_count, 0u);
}

TEST(McapFormat, StartsAndEndsWithMagic) {
  const std::string bytes = sample_file(true, 3);
  EXPECT_EQ(bytes.compare(0, 8, std::string(mc::kMagic, 8)), 0);
  EXPECT_EQ(bytes.compare(bytes.size() - 8, 8, std::string(mc::kMagic, 8)), 0);
}

TEST(McapFormat, WriterRefusesMisuse) {
  mc::Writer w;
  EXPECT_THROW(w.add_channel(3, "/x", "json"), std::invalid_argument);
  EXPECT_THROW(w.add_message(0, 0, "{}"), std::invalid_argument);
  w.finish();
  EXPECT_THROW(w.add_schema("a", "b", "c"), std::invalid_argument);
}

TEST(McapCorrupt, NotMcap) {
  EXPECT_NE(error_of("").find("offset 0: not an MCAP file"), std::string::npos);
  EXPECT_NE(error_of("hello world, not an mcap").find("not an MCAP file"), std::string::npos);
}

TEST(McapCorrupt, TruncatedAnywhere) {
  const std::string bytes = sample_file(true, 12);
  for (std::size_t n = 0; n < bytes.size(); ++n) {
    const std::string e = error_of(bytes.substr(0, n));
    ASSERT_FALSE(e.empty()) << "a file cut to " << n << " bytes was read";
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;
    EXPECT_EQ(e.rfind("offset ", 0), 0u) << e;
  }
}

TEST(McapCorrupt, AbsurdLengthIsRefusedBeforeAllocating) {
  std::string bytes = sample_file(true, 3);
  const std::size_t chunk = find_record(bytes, mc::Opcode::Chunk);
  write_u64(bytes, chunk + 1, ~std::uint64_t{0} - 3);
  const std::string e = error_of(bytes);
  EXPECT_NE(e.find("offset " + std::to_string(chunk) + ": Chunk record says 18446744073709551612 bytes"), std::string::npos) << e;
}

TEST(McapCorrupt, FlippedChunkByteFailsItsCrc) {
  std::string bytes = sample_file(true, 6);
  const std::size_t chunk = find_record(bytes, mc::Opcode::Chunk);
  bytes[bytes.size() / 2 > chunk + 100 ? chunk + 100 : chunk + 60] ^= 0x20;
  const std::string e = error_of(bytes);
  EXPECT_NE(e.find("CRC-32"), std::string::npos) << e;
}

TEST(McapCorrupt, UnchunkedFlipFailsTheDataCrc) {
  std::string bytes = sample_file(false, 6);
  const std::size_t message = find_record(bytes, mc::Opcode::Message);
  bytes[message + 9 + 22] ^= 0x01;  // inside the first message's JSON
  const std::string e = error_of(bytes);
  EXPECT_NE(e.find("CRC-32 of the data section"), std::string::npos) << e;
}

TEST(McapCorrupt, SummaryFlipFailsTheSummaryCrc) {
  std::string bytes = sample_file(true, 6);
  // The statistics' attachment_count (content offset 14) is checked by nothing but the summary's CRC.
  std::size_t pos = find_record(bytes, mc::Opcode::DataEnd);
  while (static_cast<std::uint8_t>(bytes[pos]) != static_cast<std::uint8_t>(mc::Opcode::Statistics)) pos += 9 + read_u64(bytes, pos + 1);
  bytes[pos + 9 + 14] ^= 0x01;
  const std::string e = error_of(bytes);
  EXPECT_NE(e.find("CRC-32 of the summary"), std::string::npos) << e;
}

TEST(McapCorrupt, ZeroOpcode) {
  std::string bytes = sample_file(false, 2);
  const std::size_t message = find_record(bytes, mc::Opcode::Message);
  bytes[message] = '\0';
  EXPECT_NE(error_of(bytes).find("offset " + std::to_string(message) + ": opcode 0x00 is not a record"), std::string::npos);
}

TEST(McapCorrupt, MessageOnUnknownChannel) {
  std::string bytes = sample_file(false, 2);
  const std::size_t message = find_record(bytes, mc::Opcode::Message);
  bytes[message + 9] = 9;  // channel id 9
  const std::string e = error_of(bytes);
  EXPECT_NE(e.find("Message record on channel 9, which no earlier Channel record defines"), std::string::npos) << e;
}

TEST(McapCorrupt, TrailingBytes) {
  const std::string e = error_of(sample_file(true, 2) + "xyz");
  EXPECT_NE(e.find("3 bytes after the trailing magic"), std::string::npos) << e;
}

TEST(McapCorrupt, StatisticsThatDisagree) {
  // A message record removed from an unchunked file (and the CRCs cleared) leaves statistics that overcount.
  std::string bytes = sample_file(false, 4);
  const std::size_t message = find_record(bytes, mc::Opcode::Message);
  const std::size_t length = 9 + read_u64(bytes, message + 1);
  bytes.erase(message, length);
  const std::size_t data_end = find_record(bytes, mc::Opcode::DataEnd);
  std::memset(&bytes[data_end + 9], 0, 4);
  // The footer's offsets moved by `length`; its CRC is cleared.
  const std::size_t footer = bytes.size() - 8 - 29;
  write_u64(bytes, footer + 9, read_u64(bytes, footer + 9) - length);
  write_u64(bytes, footer + 17, read_u64(bytes, footer + 17) - length);
  std::memset(&bytes[footer + 25], 0, 4);
  // The summary offsets point at the old places too: fix them.
  for (std::size_t pos = read_u64(bytes, footer + 17); pos < footer; pos += 9 + 17) write_u64(bytes, pos + 10, read_u64(bytes, pos + 10) - length);
  const std::string e = error_of(bytes);
  EXPECT_NE(e.find("Statistics record says 4 messages, the file holds 3"), std::string::npos) << e;
}

TEST(McapCorrupt, ChunkFieldsThatDoNotAddUp) {
  std::string bytes = sample_file(true, 2);
  const std::size_t chunk = find_record(bytes, mc::Opcode::Chunk);
  // The compression string (empty) is at content offset 28; a 4-byte string would shift the records,
  // so only the length is changed: the reader must stop at the named compression, or at the length.
  bytes[chunk + 9 + 28] = 4;
  const std::string e = error_of(bytes);
  EXPECT_FALSE(e.empty());
  EXPECT_EQ(e.find('\n'), std::string::npos);
}

// Random byte flips never crash the reader: it reads the file or throws McapError (the fuzzer goes further).
TEST(McapCorrupt, RandomFlipsAreReadOrRefused) {
  const std::string good = sample_file(true, 20, 400);
  std::mt19937 rng(20);
  for (int trial = 0; trial < 2000; ++trial) {
    std::string bytes = good;
    const int flips = 1 + static_cast<int>(rng() % 4);
    for (int k = 0; k < flips; ++k) bytes[rng() % bytes.size()] ^= static_cast<char>(1 + rng() % 255);
    try {
      mc::read_mcap(bytes);
    } catch (const mc::McapError& e) {
      EXPECT_LE(e.offset, bytes.size());
    }
  }
}

TEST(McapFile, UnreadableFileNamesThePath) {
  try {
    mc::read_mcap_file("/nonexistent/x.mcap");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/x.mcap: cannot open"), std::string::npos);
  }
}

}  // namespace
