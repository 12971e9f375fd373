#include "holoplan/mcap/reader.hpp"

#include "bytes.hpp"

#include <cstdio>
#include <cstring>
#include <fstream>

namespace holoplan::mcap {
namespace {

constexpr std::uint64_t kRecordPrefix = 9;  // opcode + uint64 length
constexpr std::uint64_t kFooterContent = 20;

std::string opcode_name(std::uint8_t op) {
  switch (static_cast<Opcode>(op)) {
    case Opcode::Header: return "Header";
    case Opcode::Footer: return "Footer";
    case Opcode::Schema: return "Schema";
    case Opcode::Channel: return "Channel";
    case Opcode::Message: return "Message";
    case Opcode::Chunk: return "Chunk";
    case Opcode::MessageIndex: return "Message Index";
    case Opcode::ChunkIndex: return "Chunk Index";
    case Opcode::Attachment: return "Attachment";
    case Opcode::AttachmentIndex: return "Attachment Index";
    case Opcode::Statistics: return "Statistics";
    case Opcode::Metadata: return "Metadata";
    case Opcode::MetadataIndex: return "Metadata Index";
    case Opcode::SummaryOffset: return "Summary Offset";
    case Opcode::DataEnd: return "Data End";
  }
  char buf[32];
  std::snprintf(buf, sizeof buf, "unknown record 0x%02X", op);
  return buf;
}

/// Reads fields of one record from [pos, end) of the file, each checked against the bytes left.
class Fields {
 public:
  Fields(const std::string& file, std::uint64_t begin, std::uint64_t end, std::string record)
      : file_(file), pos_(begin), end_(end), record_(std::move(record)) {}

  std::uint64_t pos() const { return pos_; }
  std::uint64_t left() const { return end_ - pos_; }

  std::uint8_t u8(const char* field) { return static_cast<std::uint8_t>(take(1, field)); }
  std::uint16_t u16(const char* field) { return static_cast<std::uint16_t>(take(2, field)); }
  std::uint32_t u32(const char* field) { return static_cast<std::uint32_t>(take(4, field)); }
  std::uint64_t u64(const char* field) { return take(8, field); }
  /// A String or uint32 length-prefixed Bytes.
  std::string string(const char* field) {
    const std::uint64_t at = pos_;
    const std::uint32_t n = u32(field);
    if (n > left()) fail(at, std::string("field '") + field + "' says " + std::to_string(n) + " bytes, only " +
                                 std::to_string(left()) + " remain in the record");
    std::string s = file_.substr(pos_, n);
    pos_ += n;
    return s;
  }
  /// The bounds [begin, end) of a uint32 (or uint64) length-prefixed span, which is skipped.
  std::pair<std::uint64_t, std::uint64_t> span32(const char* field) { return span(u32(field), field); }
  std::pair<std::uint64_t, std::uint64_t> span64(const char* field) { return span(u64(field), field); }

  [[noreturn]] void fail(std::uint64_t at, const std::string& what) const { throw McapError(at, record_ + ": " + what); }

 private:
  std::uint64_t take(int bytes, const char* field) {
    if (left() < static_cast<std::uint64_t>(bytes))
      fail(pos_, std::string("field '") + field + "' runs past the record's end");
    std::uint64_t v = 0;
    for (int i = 0; i < bytes; ++i) v |= static_cast<std::uint64_t>(static_cast<unsigned char>(file_[pos_ + i])) << (8 * i);
    pos_ += bytes;
    return v;
  }
  std::pair<std::uint64_t, std::uint64_t> span(std::uint64_t n, const char* field) {
    if (n > left()) fail(pos_, std::string("field '") + field + "' says " + std::to_string(n) + " bytes, only " +
                                   std::to_string(left()) + " remain in the record");
    const std::uint64_t begin = pos_;
    pos_ += n;
    return {begin, pos_};
  }

  const std::string& file_;
  std::uint64_t pos_, end_;
  std::string record_;
};

/// `s` with every byte outside printable ASCII shown as '?', for messages that quote a field.
std::string printable(const std::string& s) {
  std::string out = s.substr(0, 64);
  for (char& c : out)
    if (c < 0x20 || c > 0x7E) c = '?';
  return out;
}

struct Record {
  std::uint64_t offset = 0;  ///< of the opcode
  std::uint8_t op = 0;
  std::uint64_t begin = 0, end = 0;  ///< the content
  std::uint64_t next() const { return end; }
};

enum class Phase { Data, Summary, Done };

struct ChunkSeen {
  std::uint64_t length = 0, records_size = 0, start_time = 0, end_time = 0;
  std::map<std::uint64_t, std::pair<std::uint16_t, std::uint64_t>> messages;  ///< offset in records -> channel, log time
};

class Parser {
 public:
  explicit Parser(const std::string& file) : file_(file) {}

  McapFile parse() {
    if (file_.size() < sizeof kMagic || std::memcmp(file_.data(), kMagic, sizeof kMagic) != 0)
      throw McapError(0, "not an MCAP file: it does not begin with the MCAP magic bytes");
    std::uint64_t pos = sizeof kMagic;
    bool first = true;
    while (phase_ != Phase::Done) {
      const Record r = record_at(pos, file_.size(), "the file");
      if (first && r.op != static_cast<std::uint8_t>(Opcode::Header))
        throw McapError(r.offset, "the first record is " + opcode_name(r.op) + ", not a Header");
      first = false;
      ++out_.record_counts[static_cast<Opcode>(r.op)];
      top_level(r);
      pos = r.next();
    }
    const std::uint64_t left = file_.size() - pos;
    if (left < sizeof kMagic || std::memcmp(file_.data() + pos, kMagic, sizeof kMagic) != 0)
      throw McapError(pos, "no MCAP magic bytes after the footer (truncated?)");
    if (left > sizeof kMagic)
      throw McapError(pos + sizeof kMagic, std::to_string(left - sizeof kMagic) + " bytes after the trailing magic");
    check_statistics();
    return std::move(out_);
  }

 private:
  Record record_at(std::uint64_t pos, std::uint64_t end, const char* where) const {
    if (end - pos < kRecordPrefix)
      throw McapError(pos, std::string(where) + " ends inside a record's opcode and length (truncated?)");
    Record r;
    r.offset = pos;
    r.op = static_cast<std::uint8_t>(file_[pos]);
    if (r.op == 0) throw McapError(pos, "opcode 0x00 is not a record");
    std::uint64_t length = 0;
    for (int i = 0; i < 8; ++i) length |= static_cast<std::uint64_t>(static_cast<unsigned char>(file_[pos + 1 + i])) << (8 * i);
    const std::uint64_t available = end - pos - kRecordPrefix;
    if (length > available)
      throw McapError(pos, opcode_name(r.op) + " record says " + std::to_string(length) + " bytes, only " +
                               std::to_string(available) + " remain in " + where);
    r.begin = pos + kRecordPrefix;
    r.end = r.begin + length;
    return r;
  }

  Fields fields(const Record& r) const { return Fields(file_, r.begin, r.end, opcode_name(r.op) + " record"); }

  void top_level(const Record& r) {
    const auto op = static_cast<Opcode>(r.op);
    const bool summary = phase_ == Phase::Summary;
    if (summary && summary_start_ == 0 && op != Opcode::Footer && op != Opcode::SummaryOffset) summary_start_ = r.offset;
    if (summary && op == Opcode::SummaryOffset && summary_offset_start_ == 0) summary_offset_start_ = r.offset;
    if (summary && summary_offset_start_ != 0 && op != Opcode::SummaryOffset && op != Opcode::Footer)
      throw McapError(r.offset, opcode_name(r.op) + " record after the summary offsets");
    if (summary && summary_offset_start_ == 0) summary_records_[r.offset] = r.op;
    if (op != Opcode::MessageIndex) last_chunk_ = nullptr;
    switch (op) {
      case Opcode::Header: {
        if (r.offset != sizeof kMagic) throw McapError(r.offset, "a second Header record");
        Fields f = fields(r);
        out_.profile = f.string("profile");
        out_.library = f.string("library");
        return;
      }
      case Opcode::Footer: return footer(r);
      case Opcode::Schema: return schema(r);
      case Opcode::Channel: return channel(r);
      case Opcode::Message:
        if (summary) throw McapError(r.offset, "Message record after Data End");
        return message(r, nullptr);
      case Opcode::Chunk:
        if (summary) throw McapError(r.offset, "Chunk record after Data End");
        return chunk(r);
      case Opcode::MessageIndex: return message_index(r);
      case Opcode::DataEnd: {
        if (summary) throw McapError(r.offset, "a second Data End record");
        const std::uint32_t crc = fields(r).u32("data_section_crc");
        if (crc != 0) {
          const std::uint32_t actual = detail::crc32(file_.data(), r.offset);
          if (actual != crc) throw McapError(r.offset, crc_mismatch("the data section", crc, actual));
          out_.data_crc_checked = true;
        }
        phase_ = Phase::Summary;
        return;
      }
      case Opcode::ChunkIndex:
      case Opcode::Statistics:
      case Opcode::SummaryOffset:
      case Opcode::AttachmentIndex:
      case Opcode::MetadataIndex:
        if (!summary) throw McapError(r.offset, opcode_name(r.op) + " record before Data End (it belongs to the summary)");
        if (op == Opcode::ChunkIndex) return chunk_index(r);
        if (op == Opcode::Statistics) return statistics(r);
        if (op == Opcode::SummaryOffset) return summary_offset(r);
        return;
      case Opcode::Attachment:
      case Opcode::Metadata:
        if (summary) throw McapError(r.offset, opcode_name(r.op) + " record after Data End");
        return;
    }
    // Opcodes the specification reserves for later versions or extensions: skipped, as it asks.
  }

  void schema(const Record& r) {
    Fields f = fields(r);
    Schema s;
    s.id = f.u16("id");
    s.name = f.string("name");
    s.encoding = f.string("encoding");
    s.data = f.string("data");
    if (s.id == 0) return;  // invalid, and to be ignored, says the specification
    const auto it = out_.schemas.find(s.id);
    if (it == out_.schemas.end()) {
      out_.schemas.emplace(s.id, std::move(s));
    } else if (it->second.name != s.name || it->second.encoding != s.encoding || it->second.data != s.data) {
      throw McapError(r.offset, "Schema record " + std::to_string(s.id) + " differs from an earlier one with that id");
    }
  }

  void channel(const Record& r) {
    Fields f = fields(r);
    Channel c;
    c.id = f.u16("id");
    c.schema_id = f.u16("schema_id");
    c.topic = f.string("topic");
    c.message_encoding = f.string("message_encoding");
    const auto [begin, end] = f.span32("metadata");
    Fields m(file_, begin, end, "Channel record's metadata");
    while (m.left() > 0) {
      std::string key = m.string("key");
      c.metadata[key] = m.string("value");
    }
    if (c.schema_id != 0 && out_.schemas.count(c.schema_id) == 0)
      throw McapError(r.offset, "Channel record " + std::to_string(c.id) + " (" + c.topic + ") names schema " +
                                    std::to_string(c.schema_id) + ", which no earlier record defines");
    const auto it = out_.channels.find(c.id);
    if (it == out_.channels.end()) {
      out_.channels.emplace(c.id, std::move(c));
    } else if (it->second.schema_id != c.schema_id || it->second.topic != c.topic ||
               it->second.message_encoding != c.message_encoding || it->second.metadata != c.metadata) {
      throw McapError(r.offset, "Channel record " + std::to_string(c.id) + " differs from an earlier one with that id");
    }
  }

  void message(const Record& r, ChunkSeen* in_chunk) {
    Fields f = fields(r);
    Message m;
    m.channel_id = f.u16("channel_id");
    m.sequence = f.u32("sequence");
    m.log_time = f.u64("log_time");
    m.publish_time = f.u64("publish_time");
    if (out_.channels.count(m.channel_id) == 0)
      throw McapError(r.offset, "Message record on channel " + std::to_string(m.channel_id) +
                                    ", which no earlier Channel record defines");
    m.data = file_.substr(f.pos(), f.left());
    if (in_chunk) {
      if (m.log_time < in_chunk->start_time || m.log_time > in_chunk->end_time)
        throw McapError(r.offset, "Message record's log_time " + std::to_string(m.log_time) +
                                      " lies outside its chunk's message time range");
      in_chunk->messages[r.offset - chunk_records_begin_] = {m.channel_id, m.log_time};
    }
    ++out_.message_counts[m.channel_id];
    if (out_.messages.empty() || m.log_time < start_time_) start_time_ = m.log_time;
    if (out_.messages.empty() || m.log_time > end_time_) end_time_ = m.log_time;
    out_.messages.push_back(std::move(m));
  }

  void chunk(const Record& r) {
    Fields f = fields(r);
    ChunkSeen seen;
    seen.start_time = f.u64("message_start_time");
    seen.end_time = f.u64("message_end_time");
    const std::uint64_t uncompressed_size = f.u64("uncompressed_size");
    const std::uint32_t crc = f.u32("uncompressed_crc");
    const std::string compression = f.string("compression");
    const auto [begin, end] = f.span64("records");
    if (!compression.empty())
      throw McapError(r.offset, "Chunk record compressed with '" + printable(compression) + "' (only uncompressed chunks are read)");
    if (uncompressed_size != end - begin)
      throw McapError(r.offset, "Chunk record's uncompressed_size " + std::to_string(uncompressed_size) +
                                    " differs from its records' " + std::to_string(end - begin) + " bytes");
    if (crc != 0) {
      const std::uint32_t actual = detail::crc32(file_.data() + begin, end - begin);
      if (actual != crc) throw McapError(r.offset, crc_mismatch("the chunk's records", crc, actual));
    }
    seen.length = r.end - r.offset;
    seen.records_size = end - begin;
    chunk_records_begin_ = begin;
    for (std::uint64_t pos = begin; pos < end;) {
      const Record inner = record_at(pos, end, "the chunk");
      ++out_.record_counts[static_cast<Opcode>(inner.op)];
      switch (static_cast<Opcode>(inner.op)) {
        case Opcode::Schema: schema(inner); break;
        case Opcode::Channel: channel(inner); break;
        case Opcode::Message: message(inner, &seen); break;
        default:
          throw McapError(inner.offset, opcode_name(inner.op) + " record inside a chunk (only Schema, Channel and Message may be)");
      }
      pos = inner.next();
    }
    ++out_.chunk_count;
    last_chunk_ = &chunks_.emplace(r.offset, std::move(seen)).first->second;
  }

  void message_index(const Record& r) {
    if (!last_chunk_) throw McapError(r.offset, "Message Index record that does not follow a chunk");
    Fields f = fields(r);
    const std::uint16_t channel = f.u16("channel_id");
    const auto [begin, end] = f.span32("records");
    if ((end - begin) % 16 != 0) throw McapError(begin, "Message Index record's records are not (timestamp, offset) pairs");
    Fields items(file_, begin, end, "Message Index record");
    while (items.left() > 0) {
      const std::uint64_t at = items.pos();
      const std::uint64_t time = items.u64("log_time"), offset = items.u64("offset");
      const auto it = last_chunk_->messages.find(offset);
      if (it == last_chunk_->messages.end() || it->second.first != channel || it->second.second != time)
        throw McapError(at, "Message Index record (channel " + std::to_string(channel) + ") points at offset " +
                                std::to_string(offset) + ", where its chunk has no such message");
    }
    message_indexes_[r.offset] = channel;
  }

  void chunk_index(const Record& r) {
    Fields f = fields(r);
    const std::uint64_t start_time = f.u64("message_start_time"), end_time = f.u64("message_end_time");
    const std::uint64_t offset = f.u64("chunk_start_offset"), length = f.u64("chunk_length");
    const auto [begin, end] = f.span32("message_index_offsets");
    f.u64("message_index_length");
    const std::string compression = f.string("compression");
    const std::uint64_t compressed = f.u64("compressed_size"), uncompressed = f.u64("uncompressed_size");
    const auto it = chunks_.find(offset);
    if (it == chunks_.end()) throw McapError(r.offset, "Chunk Index record points at offset " + std::to_string(offset) + ", where no chunk is");
    const ChunkSeen& c = it->second;
    if (length != c.length || !compression.empty() || compressed != c.records_size || uncompressed != c.records_size ||
        start_time != c.start_time || end_time != c.end_time)
      throw McapError(r.offset, "Chunk Index record disagrees with the chunk at offset " + std::to_string(offset));
    Fields offsets(file_, begin, end, "Chunk Index record's message_index_offsets");
    while (offsets.left() > 0) {
      const std::uint64_t at = offsets.pos();
      const std::uint16_t channel = offsets.u16("channel_id");
      const std::uint64_t index = offsets.u64("offset");
      const auto m = message_indexes_.find(index);
      if (m == message_indexes_.end() || m->second != channel)
        throw McapError(at, "Chunk Index record points at offset " + std::to_string(index) +
                                " for channel " + std::to_string(channel) + "'s message index, where there is none");
    }
    ++out_.chunk_index_count;
  }

  void statistics(const Record& r) {
    if (out_.statistics) throw McapError(r.offset, "a second Statistics record");
    Fields f = fields(r);
    Statistics s;
    s.message_count = f.u64("message_count");
    s.schema_count = f.u16("schema_count");
    s.channel_count = f.u32("channel_count");
    s.attachment_count = f.u32("attachment_count");
    s.metadata_count = f.u32("metadata_count");
    s.chunk_count = f.u32("chunk_count");
    s.message_start_time = f.u64("message_start_time");
    s.message_end_time = f.u64("message_end_time");
    const auto [begin, end] = f.span32("channel_message_counts");
    Fields counts(file_, begin, end, "Statistics record's channel_message_counts");
    while (counts.left() > 0) {
      const std::uint16_t channel = counts.u16("channel_id");
      s.channel_message_counts[channel] = counts.u64("count");
    }
    statistics_offset_ = r.offset;
    out_.statistics = std::move(s);
  }

  void summary_offset(const Record& r) {
    Fields f = fields(r);
    const std::uint8_t group = f.u8("group_opcode");
    const std::uint64_t start = f.u64("group_start"), length = f.u64("group_length");
    const auto first = summary_records_.find(start);
    if (first == summary_records_.end() || first->second != group)
      throw McapError(r.offset, "Summary Offset record for " + opcode_name(group) + " points at offset " +
                                    std::to_string(start) + ", where no such summary record begins");
    if (length > summary_offset_start_ - start)
      throw McapError(r.offset, "Summary Offset record's group runs past the summary section");
  }

  void footer(const Record& r) {
    if (r.end - r.begin != kFooterContent)
      throw McapError(r.offset, "Footer record has " + std::to_string(r.end - r.begin) + " bytes, not 20");
    Fields f = fields(r);
    const std::uint64_t summary_start = f.u64("summary_start"), summary_offset_start = f.u64("summary_offset_start");
    const std::uint32_t crc = f.u32("summary_crc");
    if (summary_start != summary_start_)
      throw McapError(r.offset, "Footer's summary_start " + std::to_string(summary_start) + " is not where the summary begins (" +
                                    std::to_string(summary_start_) + ")");
    if (summary_offset_start != summary_offset_start_)
      throw McapError(r.offset, "Footer's summary_offset_start " + std::to_string(summary_offset_start) +
                                    " is not where the summary offsets begin (" + std::to_string(summary_offset_start_) + ")");
    if (crc != 0 && summary_start != 0) {
      const std::uint64_t covered_end = r.begin + 16;  // up to and including summary_offset_start
      const std::uint32_t actual = detail::crc32(file_.data() + summary_start, covered_end - summary_start);
      if (actual != crc) throw McapError(r.offset, crc_mismatch("the summary", crc, actual));
      out_.summary_crc_checked = true;
    }
    phase_ = Phase::Done;
  }

  void check_statistics() const {
    if (!out_.statistics) return;
    const Statistics& s = *out_.statistics;
    auto mismatch = [&](const std::string& what, std::uint64_t said, std::uint64_t found) {
      throw McapError(statistics_offset_, "Statistics record says " + std::to_string(said) + " " + what +
                                              ", the file holds " + std::to_string(found));
    };
    if (s.message_count != out_.messages.size()) mismatch("messages", s.message_count, out_.messages.size());
    if (s.channel_count != out_.channels.size()) mismatch("channels", s.channel_count, out_.channels.size());
    if (s.schema_count != out_.schemas.size()) mismatch("schemas", s.schema_count, out_.schemas.size());
    if (s.chunk_count != out_.chunk_count) mismatch("chunks", s.chunk_count, out_.chunk_count);
    if (!out_.messages.empty() && (s.message_start_time != start_time_ || s.message_end_time != end_time_))
      throw McapError(statistics_offset_, "Statistics record's message time range differs from the messages'");
    if (!s.channel_message_counts.empty()) {
      for (const auto& [channel, count] : out_.message_counts) {
        const auto it = s.channel_message_counts.find(channel);
        if (it == s.channel_message_counts.end() || it->second != count)
          mismatch("messages on channel " + std::to_string(channel),
                   it == s.channel_message_counts.end() ? 0 : it->second, count);
      }
      for (const auto& [channel, count] : s.channel_message_counts)
        if (count != 0 && out_.message_counts.count(channel) == 0)
          mismatch("messages on channel " + std::to_string(channel), count, 0);
    }
  }

  static std::string crc_mismatch(const char* what, std::uint32_t said, std::uint32_t actual) {
    char buf[120];
    std::snprintf(buf, sizeof buf, "CRC-32 of %s is 0x%08X, the record says 0x%08X", what, actual, said);
    return buf;
  }

  const std::string& file_;
  McapFile out_;
  Phase phase_ = Phase::Data;
  std::uint64_t summary_start_ = 0, summary_offset_start_ = 0, statistics_offset_ = 0;
  std::uint64_t chunk_records_begin_ = 0, start_time_ = 0, end_time_ = 0;
  std::map<std::uint64_t, ChunkSeen> chunks_;                 ///< by file offset
  const ChunkSeen* last_chunk_ = nullptr;                     ///< the chunk the message indexes now follow
  std::map<std::uint64_t, std::uint16_t> message_indexes_;    ///< file offset -> channel
  std::map<std::uint64_t, std::uint8_t> summary_records_;     ///< file offset -> opcode
};

std::string error_text(std::uint64_t offset, const std::string& what, const std::string& file) {
  return (file.empty() ? "" : file + ": ") + "offset " + std::to_string(offset) + ": " + what;
}

}  // namespace

McapError::McapError(std::uint64_t at, const std::string& what, const std::string& file)
    : std::runtime_error(error_text(at, what, file)), offset(at), reason(what) {}

const Channel* McapFile::channel(const std::string& topic) const {
  for (const auto& [id, c] : channels)
    if (c.topic == topic) return &c;
  return nullptr;
}

std::vector<const Message*> McapFile::messages_on(const std::string& topic) const {
  std::vector<const Message*> out;
  const Channel* c = channel(topic);
  if (!c) return out;
  for (const Message& m : messages)
    if (m.channel_id == c->id) out.push_back(&m);
  return out;
}

McapFile read_mcap(const std::string& bytes) { return Parser(bytes).parse(); }

McapFile read_mcap_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw std::runtime_error(path + ": cannot open for reading");
  const std::streamoff size = in.tellg();
  if (size < 0) throw std::runtime_error(path + ": cannot read (not a regular file?)");
  if (static_cast<std::uint64_t>(size) > kMaxFileBytes)
    throw std::runtime_error(path + ": " + std::to_string(size) + " bytes, more than the 4 GiB this reader takes");
  std::string bytes(static_cast<std::size_t>(size), '\0');
  in.seekg(0);
  if (!in.read(bytes.data(), size)) throw std::runtime_error(path + ": read error");
  try {
    return read_mcap(bytes);
  } catch (const McapError& e) {
    throw McapError(e.offset, e.reason, path);
  }
}

}  // namespace holoplan::mcap
