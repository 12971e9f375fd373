#pragma once
/// \file protocol.hpp
/// The executor <-> vehicle wire format (docs/protocol.md): a fixed 32-byte little-endian header
/// followed by a fixed-size payload per message type, protected by a CRC-32 of the whole packet.
/// Encoding and decoding never allocate; a PacketFilter drops stale, duplicate, out-of-order and
/// corrupt packets and counts each reason.

#include <array>
#include <cstddef>
#include <cstdint>

namespace holoplan::executor {

constexpr std::uint32_t kProtocolMagic = 0x4E4C5048;  ///< "HPLN" read as little-endian bytes
constexpr std::uint16_t kProtocolVersion = 2;
constexpr std::size_t kHeaderSize = 32;
constexpr std::size_t kMaxPacketSize = 128;  ///< every packet fits; receive buffers use this size

/// Message types; the payload of each is fixed (see docs/protocol.md).
enum class MessageType : std::uint16_t {
  Command = 1,          ///< executor -> vehicle: four motor velocity references
  Telemetry = 2,        ///< vehicle -> executor: encoders, motor velocities, status
  Stop = 3,             ///< executor -> vehicle: controlled stop, hold zero until the next Command
  EStop = 4,            ///< executor -> vehicle: emergency stop, latched until ClearEStop
  ClearEStop = 5,       ///< executor -> vehicle
  Heartbeat = 6,        ///< either way, empty: "I am alive" (does not feed the motor watchdog)
  Step = 7,             ///< executor -> simulator in lock-step mode: advance simulated time
  PoseMeasurement = 8,  ///< vehicle -> executor: absolute pose sensor reading, with its noise
  GroundTruth = 9,      ///< simulator -> executor: the true pose, for logs, scoring and the start check
  Reset = 10,           ///< executor -> simulator: put the simulated vehicle at rest at a pose (a vehicle drops it)
};
const char* to_string(MessageType t);

/// Status flags carried in Telemetry.
enum class StatusFlag : std::uint32_t {
  WatchdogTripped = 1u << 0,  ///< no valid command within the watchdog period; motors ramping to zero
  EStopLatched = 1u << 1,     ///< e-stop received; ignores commands until ClearEStop
  LockStep = 1u << 2,         ///< simulated time advances only on Step
  Stopped = 1u << 3,          ///< Stop received; holding zero until the next Command
  AtRest = 1u << 4,           ///< all four motors below the at-rest speed
  Saturated = 1u << 5,        ///< a motor's local loop hit its voltage or current limit this period
  CommandRejected = 1u << 6,  ///< the last Command was invalid (a non-finite or over-limit reference) and dropped
};
constexpr std::uint32_t flag(StatusFlag f) { return static_cast<std::uint32_t>(f); }

/// Header fields (the CRC and payload length are filled in by encode()).
struct Header {
  MessageType type = MessageType::Heartbeat;
  std::uint32_t session = 0;     ///< random per sender start; a new session resets the receiver's filter
  std::uint32_t sequence = 0;    ///< strictly increasing per sender and session
  std::uint64_t timestamp_ns = 0;  ///< sender's clock (monotonic or simulated), ns
};

/// Four motor velocity references at the driven shafts, rad/s, indexed by kinematics::Motor
/// (rod front, rod rear, sprocket front, sprocket rear).
struct CommandPayload {
  double motor_velocity[4] = {0, 0, 0, 0};
};

struct TelemetryPayload {
  std::uint64_t sim_time_ns = 0;        ///< vehicle time of the sample
  std::int64_t encoder_counts[4] = {0, 0, 0, 0};  ///< absolute counts since start, per motor
  double motor_velocity[4] = {0, 0, 0, 0};        ///< measured, rad/s at the driven shaft
  std::uint32_t status = 0;             ///< StatusFlag bits
  std::uint32_t last_command_sequence = 0;
};

struct StepPayload {
  std::uint64_t dt_ns = 0;  ///< advance simulated time by this much
};

/// Where Reset puts the simulated vehicle (world frame), at rest.
struct ResetPayload {
  double x = 0, y = 0, theta = 0;  ///< m, m, rad
};

/// Absolute pose (world frame) with the sensor's 1-sigma noise.
struct PosePayload {
  std::uint64_t sim_time_ns = 0;  ///< time the pose was sampled
  double x = 0, y = 0, theta = 0;  ///< m, m, rad
  double sigma_xy = 0;             ///< m
  double sigma_theta = 0;          ///< rad
};

/// A decoded packet: header plus the payload that its type selects.
struct Message {
  Header header;
  CommandPayload command;      ///< valid when header.type == Command
  TelemetryPayload telemetry;  ///< Telemetry
  StepPayload step;            ///< Step
  PosePayload pose;            ///< PoseMeasurement and GroundTruth
  ResetPayload reset;          ///< Reset
};

/// Payload length of a type, bytes.
std::size_t payload_size(MessageType t);

using PacketBuffer = std::array<std::uint8_t, kMaxPacketSize>;

/// Writes header + payload of m.header.type into buf; returns the packet length in bytes.
std::size_t encode(const Message& m, PacketBuffer& buf);

/// Why a packet was not accepted.
enum class DecodeStatus {
  Ok,
  TooShort,       ///< shorter than a header
  BadMagic,
  BadVersion,
  BadType,
  BadLength,      ///< payload length field disagrees with the type or the datagram size
  BadCrc,
};
const char* to_string(DecodeStatus s);

/// Parses and checks one datagram (magic, version, type, lengths, CRC). Never allocates or throws.
DecodeStatus decode(const std::uint8_t* data, std::size_t size, Message& out);

/// CRC-32 (IEEE 802.3, reflected, as zlib's crc32).
std::uint32_t crc32(const std::uint8_t* data, std::size_t size);

/// Counts of dropped packets per reason.
struct DropCounters {
  std::uint64_t accepted = 0;
  std::uint64_t corrupt = 0;       ///< any DecodeStatus other than Ok
  std::uint64_t duplicate = 0;     ///< same sequence as the last accepted
  std::uint64_t out_of_order = 0;  ///< sequence below the last accepted
  std::uint64_t stale = 0;         ///< timestamp more than max_age behind the newest accepted
  std::uint64_t dropped() const { return corrupt + duplicate + out_of_order + stale; }
};

enum class FilterVerdict { Accepted, Corrupt, Duplicate, OutOfOrder, Stale };
const char* to_string(FilterVerdict v);

/// Receiver-side validation of one sender's stream: decodes, then accepts only packets whose sequence
/// increases and whose timestamp is not older than max_age_ns behind the newest accepted timestamp.
class PacketFilter {
 public:
  explicit PacketFilter(std::uint64_t max_age_ns = 200'000'000) : max_age_ns_(max_age_ns) {}

  /// Decodes `data`; on Accepted fills `out`. Counts every verdict.
  FilterVerdict accept(const std::uint8_t* data, std::size_t size, Message& out);
  const DropCounters& counters() const { return counters_; }
  /// Forget the sender (e.g. a new executor connects).
  void reset();

 private:
  std::uint64_t max_age_ns_;
  bool have_last_ = false;
  std::uint32_t session_ = 0;
  std::uint32_t last_sequence_ = 0;
  std::uint64_t newest_timestamp_ns_ = 0;
  DropCounters counters_;
};

/// One PacketFilter per message type of a sender: on a link that reorders, a newer packet of one
/// type (say GroundTruth) must not make an older packet of another (Telemetry) look out of order.
class StreamFilter {
 public:
  explicit StreamFilter(std::uint64_t max_age_ns = 200'000'000);
  FilterVerdict accept(const std::uint8_t* data, std::size_t size, Message& out);
  /// Sum over the message types.
  DropCounters counters() const;
  void reset();

 private:
  static constexpr int kTypes = 11;
  PacketFilter filters_[kTypes];
  std::uint64_t corrupt_ = 0;
};

/// Stamps headers for one sender: fixed session id, increasing sequence numbers.
class PacketStamper {
 public:
  explicit PacketStamper(std::uint32_t session) : session_(session) {}
  /// Fills m.header's session and next sequence, with the given timestamp and type.
  void stamp(Message& m, MessageType type, std::uint64_t timestamp_ns);
  std::uint32_t session() const { return session_; }

 private:
  std::uint32_t session_;
  std::uint32_t sequence_ = 0;
};

}  // namespace holoplan::executor
