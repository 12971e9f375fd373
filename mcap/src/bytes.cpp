#include "bytes.hpp"

#include <zlib.h>

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace holoplan::mcap::detail {

void put_string(std::string& out, const std::string& s) {
  if (s.size() > std::numeric_limits<std::uint32_t>::max())
    throw std::length_error("mcap: a string or byte field longer than 4 GiB");
  put_u32(out, static_cast<std::uint32_t>(s.size()));
  out += s;
}

std::uint32_t crc32(const char* data, std::size_t size, std::uint32_t crc) {
  // zlib takes at most a uInt per call.
  while (size > 0) {
    const uInt n = static_cast<uInt>(std::min<std::size_t>(size, std::numeric_limits<uInt>::max()));
    crc = static_cast<std::uint32_t>(::crc32(crc, reinterpret_cast<const Bytef*>(data), n));
    data += n;
    size -= n;
  }
  return crc;
}

}  // namespace holoplan::mcap::detail
