// libFuzzer target: the MCAP reader. Any input is either read or refused with McapError; what it
// reads must be self-consistent (every message on a channel it lists, counts that add up).
#include <cstddef>
#include <cstdint>
#include <string>

#include "holoplan/mcap/reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  try {
    const holoplan::mcap::McapFile f = holoplan::mcap::read_mcap(bytes);
    std::uint64_t counted = 0;
    for (const auto& [channel, count] : f.message_counts) {
      if (f.channels.count(channel) == 0) __builtin_trap();
      counted += count;
    }
    if (counted != f.messages.size()) __builtin_trap();
    for (const auto& [id, c] : f.channels)
      if (c.schema_id != 0 && f.schemas.count(c.schema_id) == 0) __builtin_trap();
  } catch (const holoplan::mcap::McapError& e) {
    if (e.offset > size) __builtin_trap();  // an error names a place inside the input
  }
  return 0;
}
