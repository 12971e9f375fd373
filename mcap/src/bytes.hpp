// Little-endian serialisation of MCAP's field types (private to the module).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace holoplan::mcap::detail {

inline void put_u8(std::string& out, std::uint8_t v) { out.push_back(static_cast<char>(v)); }
inline void put_u16(std::string& out, std::uint16_t v) {
  for (int i = 0; i < 2; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
}
inline void put_u32(std::string& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
}
inline void put_u64(std::string& out, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
}
/// String and uint32 length-prefixed bytes share one layout. Throws std::length_error past 4 GiB.
void put_string(std::string& out, const std::string& s);

/// CRC-32 (IEEE, as zlib computes it) of `size` bytes, continuing from `crc` (0 to start).
std::uint32_t crc32(const char* data, std::size_t size, std::uint32_t crc = 0);

}  // namespace holoplan::mcap::detail
