// libFuzzer target: the link's decoder and both ends' gates (protocol version 4).
// Input: one mode byte, then datagrams each prefixed by a one-byte length. Mode bit 0 signs each
// datagram first (fixes its CRC and tag under the fuzzer's key), so that the code after the tag
// check (the handshake, the sessions, the sequence filters) is reached too; unsigned datagrams test
// that nothing unauthenticated gets past the tag.
#include "holoplan/executor/protocol.hpp"

#include <cstddef>
#include <cstdint>
#include <cstring>

namespace ex = holoplan::executor;

namespace {

const ex::LinkKey& fuzz_key() {
  static const ex::LinkKey key(std::array<std::uint8_t, ex::kKeySize>{1, 2, 3, 4, 5, 6, 7, 8});
  return key;
}

// Re-encodes a decoded message: the bytes must be the datagram's (decode and encode agree).
void check_round_trip(const std::uint8_t* data, std::size_t size, const ex::Message& m, const ex::LinkAuth& auth) {
  ex::PacketBuffer again;
  const std::size_t n = ex::encode(m, again, auth);
  if (n != size || std::memcmp(again.data(), data, size) != 0) __builtin_trap();
}

// Gives a datagram of a known type and length a valid CRC and tag (by re-encoding its decoded
// header and payload with the CRC and tag checks bypassed through an insecure decode).
std::size_t sign(std::uint8_t* buf, std::size_t size, const ex::LinkAuth& auth) {
  if (size < ex::kHeaderSize + ex::kTagSize) return size;
  // Recompute the CRC over header and payload so that an insecure decode accepts it.
  const std::size_t body = size - ex::kTagSize;
  std::memset(buf + 28, 0, 4);
  const std::uint32_t crc = ex::crc32(buf, body);
  for (int i = 0; i < 4; ++i) buf[28 + i] = static_cast<std::uint8_t>(crc >> (8 * i));
  ex::Message m;
  if (ex::decode(buf, size, m) != ex::DecodeStatus::Ok) return size;
  ex::PacketBuffer out;
  const std::size_t n = ex::encode(m, out, auth);
  std::memcpy(buf, out.data(), n);
  return n;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const bool signed_input = data[0] & 1;
  static ex::LinkAuth plain;
  ex::VehicleLink vehicle(fuzz_key());
  ex::ExecutorLink executor(fuzz_key());
  std::size_t at = 1;
  while (at < size) {
    const std::size_t len = data[at++];
    if (len > size - at) break;
    ex::PacketBuffer buf{};
    const std::size_t n = len < buf.size() ? len : buf.size();
    std::memcpy(buf.data(), data + at, n);
    at += len;
    std::size_t used = n;
    ex::Message m;
    // The plain decoder: whatever it accepts re-encodes to the same bytes.
    if (ex::decode(buf.data(), used, m, plain) == ex::DecodeStatus::Ok) {
      ex::Message zero_tag = m;
      ex::PacketBuffer check;
      const std::size_t k = ex::encode(zero_tag, check, plain);
      if (k != used || std::memcmp(check.data(), buf.data(), used - ex::kTagSize) != 0) __builtin_trap();
    }
    // Signed as the executor for the vehicle's gate, as the vehicle for the executor's.
    ex::PacketBuffer other = buf;
    std::size_t other_used = used;
    if (signed_input) {
      used = sign(buf.data(), used, vehicle.auth().peer());
      other_used = sign(other.data(), other_used, executor.auth().peer());
    }
    // The authenticated path at both ends; an accepted message must be exactly what was sent.
    if (vehicle.accept(buf.data(), used, m) == ex::LinkVerdict::Accepted) check_round_trip(buf.data(), used, m, vehicle.auth().peer());
    if (vehicle.accept(buf.data(), used, m) == ex::LinkVerdict::Accepted) __builtin_trap();  // a replay
    if (executor.accept(other.data(), other_used, m) == ex::LinkVerdict::Accepted)
      check_round_trip(other.data(), other_used, m, executor.auth().peer());
    if (!signed_input && (vehicle.counters().accepted != 0 || vehicle.hellos() != 0)) __builtin_trap();
  }
  return 0;
}
