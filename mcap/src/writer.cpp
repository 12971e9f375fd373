#include "holoplan/mcap/writer.hpp"

#include "bytes.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace holoplan::mcap {
namespace {

using detail::put_string;
using detail::put_u16;
using detail::put_u32;
using detail::put_u64;
using detail::put_u8;

void put_record(std::string& out, Opcode op, const std::string& content) {
  put_u8(out, static_cast<std::uint8_t>(op));
  put_u64(out, content.size());
  out += content;
}

}  // namespace

std::string WriterOptions::validate() const {
  if (chunked && chunk_size == 0) return "chunk_size must be > 0";
  return "";
}

Writer::Writer(WriterOptions options) : options_(std::move(options)) {
  if (const std::string why = options_.validate(); !why.empty()) throw std::invalid_argument("mcap writer: " + why);
  file_.assign(kMagic, sizeof kMagic);
  std::string header;
  put_string(header, options_.profile);
  put_string(header, options_.library);
  put_record(file_, Opcode::Header, header);
}

void Writer::append_record(Opcode op, const std::string& content) {
  put_record(options_.chunked ? chunk_ : file_, op, content);
}

std::uint16_t Writer::add_schema(const std::string& name, const std::string& encoding, const std::string& data) {
  if (finished_) throw std::invalid_argument("mcap writer: add_schema after finish");
  if (schema_records_.size() >= std::numeric_limits<std::uint16_t>::max())
    throw std::invalid_argument("mcap writer: more than 65535 schemas");
  const auto id = static_cast<std::uint16_t>(schema_records_.size() + 1);  // 0 means "no schema"
  std::string content;
  put_u16(content, id);
  put_string(content, name);
  put_string(content, encoding);
  put_string(content, data);
  append_record(Opcode::Schema, content);
  schema_records_.push_back(std::move(content));
  return id;
}

std::uint16_t Writer::add_channel(std::uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                                  const std::map<std::string, std::string>& metadata) {
  if (finished_) throw std::invalid_argument("mcap writer: add_channel after finish");
  if (schema_id > schema_records_.size())
    throw std::invalid_argument("mcap writer: channel " + topic + ": no schema " + std::to_string(schema_id));
  if (channel_records_.size() > std::numeric_limits<std::uint16_t>::max())
    throw std::invalid_argument("mcap writer: more than 65536 channels");
  const auto id = static_cast<std::uint16_t>(channel_records_.size());
  std::string entries;
  for (const auto& [key, value] : metadata) {
    put_string(entries, key);
    put_string(entries, value);
  }
  std::string content;
  put_u16(content, id);
  put_u16(content, schema_id);
  put_string(content, topic);
  put_string(content, message_encoding);
  put_string(content, entries);  // a map is its entries' bytes with a uint32 length
  append_record(Opcode::Channel, content);
  channel_records_.push_back(std::move(content));
  channel_counts_.push_back(0);
  return id;
}

void Writer::add_message(std::uint16_t channel_id, std::uint64_t log_time_ns, const std::string& data) {
  if (finished_) throw std::invalid_argument("mcap writer: add_message after finish");
  if (channel_id >= channel_records_.size())
    throw std::invalid_argument("mcap writer: message on unknown channel " + std::to_string(channel_id));
  std::string content;
  content.reserve(22 + data.size());
  put_u16(content, channel_id);
  put_u32(content, static_cast<std::uint32_t>(channel_counts_[channel_id]++));
  put_u64(content, log_time_ns);
  put_u64(content, log_time_ns);
  content += data;
  if (options_.chunked) {
    chunk_index_[channel_id].emplace_back(log_time_ns, chunk_.size());
    chunk_start_ = chunk_has_messages_ ? std::min(chunk_start_, log_time_ns) : log_time_ns;
    chunk_end_ = chunk_has_messages_ ? std::max(chunk_end_, log_time_ns) : log_time_ns;
    chunk_has_messages_ = true;
  }
  append_record(Opcode::Message, content);
  start_time_ = message_count_ == 0 ? log_time_ns : std::min(start_time_, log_time_ns);
  end_time_ = message_count_ == 0 ? log_time_ns : std::max(end_time_, log_time_ns);
  ++message_count_;
  if (options_.chunked && chunk_.size() >= options_.chunk_size) close_chunk();
}

void Writer::close_chunk() {
  if (chunk_.empty()) return;
  ChunkIndexEntry entry;
  entry.start_time = chunk_has_messages_ ? chunk_start_ : 0;
  entry.end_time = chunk_has_messages_ ? chunk_end_ : 0;
  entry.offset = file_.size();
  entry.records_size = chunk_.size();
  std::string content;
  content.reserve(chunk_.size() + 40);
  put_u64(content, entry.start_time);
  put_u64(content, entry.end_time);
  put_u64(content, chunk_.size());
  put_u32(content, detail::crc32(chunk_.data(), chunk_.size()));
  put_string(content, "");  // no compression
  put_u64(content, chunk_.size());
  content += chunk_;
  put_record(file_, Opcode::Chunk, content);
  entry.length = file_.size() - entry.offset;

  const std::uint64_t index_start = file_.size();
  for (auto& [channel, items] : chunk_index_) {
    std::stable_sort(items.begin(), items.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    entry.index_offsets[channel] = file_.size();
    std::string index;
    put_u16(index, channel);
    put_u32(index, static_cast<std::uint32_t>(items.size() * 16));
    for (const auto& [time, offset] : items) {
      put_u64(index, time);
      put_u64(index, offset);
    }
    put_record(file_, Opcode::MessageIndex, index);
  }
  entry.index_length = file_.size() - index_start;
  chunk_indexes_.push_back(std::move(entry));
  chunk_.clear();
  chunk_index_.clear();
  chunk_has_messages_ = false;
}

std::string Writer::finish() {
  if (finished_) throw std::invalid_argument("mcap writer: finish called twice");
  finished_ = true;
  close_chunk();
  std::string data_end;
  put_u32(data_end, detail::crc32(file_.data(), file_.size()));
  put_record(file_, Opcode::DataEnd, data_end);

  // The summary: one group of records per opcode, each group's place in a Summary Offset record.
  const std::uint64_t summary_start = file_.size();
  std::vector<std::pair<Opcode, std::pair<std::uint64_t, std::uint64_t>>> groups;
  auto group = [&](Opcode op, const std::vector<std::string>& contents) {
    if (contents.empty()) return;
    const std::uint64_t start = file_.size();
    for (const std::string& c : contents) put_record(file_, op, c);
    groups.push_back({op, {start, file_.size() - start}});
  };
  group(Opcode::Schema, schema_records_);
  group(Opcode::Channel, channel_records_);
  std::vector<std::string> chunk_index_records;
  for (const ChunkIndexEntry& e : chunk_indexes_) {
    std::string c, offsets;
    for (const auto& [channel, offset] : e.index_offsets) {
      put_u16(offsets, channel);
      put_u64(offsets, offset);
    }
    put_u64(c, e.start_time);
    put_u64(c, e.end_time);
    put_u64(c, e.offset);
    put_u64(c, e.length);
    put_string(c, offsets);
    put_u64(c, e.index_length);
    put_string(c, "");
    put_u64(c, e.records_size);
    put_u64(c, e.records_size);
    chunk_index_records.push_back(std::move(c));
  }
  group(Opcode::ChunkIndex, chunk_index_records);
  std::string stats, counts;
  for (std::size_t ch = 0; ch < channel_counts_.size(); ++ch) {
    put_u16(counts, static_cast<std::uint16_t>(ch));
    put_u64(counts, channel_counts_[ch]);
  }
  put_u64(stats, message_count_);
  put_u16(stats, static_cast<std::uint16_t>(schema_records_.size()));
  put_u32(stats, static_cast<std::uint32_t>(channel_records_.size()));
  put_u32(stats, 0);  // attachments
  put_u32(stats, 0);  // metadata
  put_u32(stats, static_cast<std::uint32_t>(chunk_indexes_.size()));
  put_u64(stats, start_time_);
  put_u64(stats, end_time_);
  put_string(stats, counts);
  group(Opcode::Statistics, {stats});

  const std::uint64_t summary_offset_start = file_.size();
  for (const auto& [op, range] : groups) {
    std::string c;
    put_u8(c, static_cast<std::uint8_t>(op));
    put_u64(c, range.first);
    put_u64(c, range.second);
    put_record(file_, Opcode::SummaryOffset, c);
  }
  // The footer's CRC covers the summary, the summary offsets and the footer up to the CRC itself.
  put_u8(file_, static_cast<std::uint8_t>(Opcode::Footer));
  put_u64(file_, 20);
  put_u64(file_, summary_start);
  put_u64(file_, summary_offset_start);
  put_u32(file_, detail::crc32(file_.data() + summary_start, file_.size() - summary_start));
  file_.append(kMagic, sizeof kMagic);
  return std::move(file_);
}

}  // namespace holoplan::mcap
