#pragma once
/// \file writer.hpp
/// An MCAP writer (MCAP specification, major version 0): header, schemas, channels and messages in
/// uncompressed chunks with message indexes, a data-end record with the data section's CRC, and a
/// summary (schemas, channels, chunk indexes, statistics, summary offsets) that indexed readers use.
/// The file is built in memory; the caller writes the bytes (atomically) where it wants them.

#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace holoplan::mcap {

/// The eight bytes an MCAP file begins and ends with.
inline constexpr char kMagic[8] = {'\x89', 'M', 'C', 'A', 'P', '0', '\r', '\n'};

/// Record opcodes (one byte before each record's uint64 length).
enum class Opcode : std::uint8_t {
  Header = 0x01,
  Footer = 0x02,
  Schema = 0x03,
  Channel = 0x04,
  Message = 0x05,
  Chunk = 0x06,
  MessageIndex = 0x07,
  ChunkIndex = 0x08,
  Attachment = 0x09,
  AttachmentIndex = 0x0A,
  Statistics = 0x0B,
  Metadata = 0x0C,
  MetadataIndex = 0x0D,
  SummaryOffset = 0x0E,
  DataEnd = 0x0F,
};

struct WriterOptions {
  std::string profile;               ///< the header's profile ("" : none of the well-known ones)
  std::string library = "holoplan";  ///< the header's library string
  bool chunked = true;               ///< messages in chunks (indexed); false: directly in the data section
  std::size_t chunk_size = 1 << 20;  ///< bytes of records after which a chunk is closed
  /// "" when usable, else what is wrong.
  std::string validate() const;
};

/// Builds one MCAP file. Schemas and channels are added before the messages that use them; message
/// log times are nanoseconds on the caller's epoch and need not be ordered. Throws
/// std::invalid_argument on misuse (an unknown schema or channel id, more than 65535 schemas or
/// channels, a call after finish()).
class Writer {
 public:
  explicit Writer(WriterOptions options = {});

  /// Adds a schema record; returns its id (1, 2, ...).
  std::uint16_t add_schema(const std::string& name, const std::string& encoding, const std::string& data);
  /// Adds a channel on `schema_id` (0: no schema); returns its id (0, 1, ...).
  std::uint16_t add_channel(std::uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                            const std::map<std::string, std::string>& metadata = {});
  /// Adds a message; its sequence number counts the channel's messages from 0; publish time = log time.
  void add_message(std::uint16_t channel_id, std::uint64_t log_time_ns, const std::string& data);

  /// Closes the data section, writes the summary and footer, and returns the whole file.
  std::string finish();

  std::uint64_t message_count() const { return message_count_; }

 private:
  struct ChunkIndexEntry {
    std::uint64_t start_time = 0, end_time = 0, offset = 0, length = 0, index_length = 0, records_size = 0;
    std::map<std::uint16_t, std::uint64_t> index_offsets;
  };
  void append_record(Opcode op, const std::string& content);  // to the chunk when chunked, else to the file
  void close_chunk();

  WriterOptions options_;
  std::string file_;                 ///< bytes written so far
  std::vector<std::string> schema_records_, channel_records_;  ///< contents, repeated in the summary
  std::vector<std::uint64_t> channel_counts_;  ///< messages per channel id
  std::uint64_t message_count_ = 0, start_time_ = 0, end_time_ = 0;
  // The open chunk: its records, time range and per-channel (log time, offset) index.
  std::string chunk_;
  std::uint64_t chunk_start_ = 0, chunk_end_ = 0;
  bool chunk_has_messages_ = false;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index_;
  std::vector<ChunkIndexEntry> chunk_indexes_;
  bool finished_ = false;
};

}  // namespace holoplan::mcap
