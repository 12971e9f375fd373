#pragma once
/// \file udp_link.hpp
/// A non-blocking UDP socket (POSIX) for the executor <-> vehicle link. Send and receive work on
/// caller-owned fixed buffers, so the steady-state loop allocates nothing.

#include "holoplan/executor/protocol.hpp"

#include <cstdint>
#include <string>

namespace holoplan::executor {

/// An IPv4 address and port.
struct Endpoint {
  std::uint32_t address = 0x7F000001;  ///< host byte order; 127.0.0.1 by default
  std::uint16_t port = 0;
  std::string to_string() const;  ///< "a.b.c.d:port"
};

/// Parses "HOST:PORT" (HOST a dotted IPv4 address or "localhost"). Throws std::invalid_argument
/// naming the text on anything else.
Endpoint parse_endpoint(const std::string& text);
/// Parses a link URL "udp://HOST:PORT". Throws std::invalid_argument naming the URL.
Endpoint parse_link_url(const std::string& url);

/// One UDP socket, bound at construction, non-blocking. Move-only.
class UdpSocket {
 public:
  /// Binds to `local` (port 0: the system picks one). Throws std::runtime_error with errno text when
  /// the socket cannot be made, std::system_error (its errno as the code) when it cannot be bound.
  explicit UdpSocket(const Endpoint& local);
  ~UdpSocket();
  UdpSocket(UdpSocket&& other) noexcept;
  UdpSocket& operator=(UdpSocket&& other) noexcept;
  UdpSocket(const UdpSocket&) = delete;
  UdpSocket& operator=(const UdpSocket&) = delete;

  /// The bound address (with the system-chosen port).
  Endpoint local() const;
  /// Sends one datagram; false on a send error (the link is lossy anyway; the caller counts it).
  bool send_to(const Endpoint& to, const std::uint8_t* data, std::size_t size);
  /// Receives one datagram if one is waiting: its size (0 when none), and the sender in `from`.
  std::size_t receive(PacketBuffer& buf, Endpoint& from);
  /// Waits up to timeout_ns for a datagram to be readable; true if one is.
  bool wait_readable(std::int64_t timeout_ns);

  /// Encodes (authenticated by `auth`) and sends one message.
  bool send_message(const Endpoint& to, const Message& m, const LinkAuth& auth = kInsecureAuth);

 private:
  int fd_ = -1;
  PacketBuffer send_buf_{};
};

/// Puts the calling thread in SCHED_FIFO at `priority` (1..99); false when not permitted (then
/// nothing changes). For the control loop and the simulator on a busy machine.
bool set_realtime_priority(int priority);

/// Monotonic clock, ns.
std::uint64_t monotonic_ns();
/// Sleeps until the monotonic clock reads `deadline_ns` (absolute; no drift across periods).
void sleep_until_ns(std::uint64_t deadline_ns);

}  // namespace holoplan::executor
