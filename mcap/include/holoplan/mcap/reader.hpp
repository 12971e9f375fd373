#pragma once
/// \file reader.hpp
/// An MCAP reader that validates what it reads: magic bytes, the header first and the footer last,
/// every record's length against the bytes left (before anything is allocated for it), the fields
/// inside each record, chunks (uncompressed only) and their CRCs, the data section's and the
/// summary's CRCs when the writer gave them, that messages name known channels and channels known
/// schemas, and that the summary (statistics, chunk indexes) agrees with the data.

#include "holoplan/mcap/writer.hpp"

#include <cstdint>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace holoplan::mcap {

/// A malformed file: what() is one line, "[file: ]offset N: what is wrong".
struct McapError : std::runtime_error {
  McapError(std::uint64_t offset, const std::string& what, const std::string& file = "");
  std::uint64_t offset;  ///< byte offset in the file where the problem was found
  std::string reason;    ///< what is wrong, without the file and offset
};

struct Schema {
  std::uint16_t id = 0;
  std::string name, encoding, data;
};

struct Channel {
  std::uint16_t id = 0, schema_id = 0;
  std::string topic, message_encoding;
  std::map<std::string, std::string> metadata;
};

struct Message {
  std::uint16_t channel_id = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time = 0, publish_time = 0;  ///< ns
  std::string data;
};

struct Statistics {
  std::uint64_t message_count = 0;
  std::uint16_t schema_count = 0;
  std::uint32_t channel_count = 0, attachment_count = 0, metadata_count = 0, chunk_count = 0;
  std::uint64_t message_start_time = 0, message_end_time = 0;
  std::map<std::uint16_t, std::uint64_t> channel_message_counts;
};

/// What a file holds, in file order.
struct McapFile {
  std::string profile, library;
  std::map<std::uint16_t, Schema> schemas;
  std::map<std::uint16_t, Channel> channels;
  std::vector<Message> messages;
  std::map<std::uint16_t, std::uint64_t> message_counts;  ///< per channel, counted from `messages`
  std::optional<Statistics> statistics;                 ///< the summary's, when the file has one
  std::map<Opcode, std::uint64_t> record_counts;        ///< every record, those inside chunks included
  std::uint64_t chunk_count = 0, chunk_index_count = 0;
  bool data_crc_checked = false, summary_crc_checked = false;

  const Channel* channel(const std::string& topic) const;
  /// The messages on `topic`, in file order.
  std::vector<const Message*> messages_on(const std::string& topic) const;
};

/// Largest file read_mcap_file reads, bytes.
inline constexpr std::uint64_t kMaxFileBytes = std::uint64_t{1} << 32;

/// Parses and validates a whole file held in memory. Throws McapError.
McapFile read_mcap(const std::string& bytes);
/// Reads `path` and parses it; an unreadable file or a malformed one throws std::runtime_error
/// (McapError for a malformed one) whose message starts with the path.
McapFile read_mcap_file(const std::string& path);

}  // namespace holoplan::mcap
