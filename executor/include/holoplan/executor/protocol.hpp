#pragma once
/// \file protocol.hpp
/// The executor <-> vehicle wire format (docs/protocol.md): a fixed 32-byte little-endian header,
/// a fixed-size payload per message type and a 32-byte authentication tag (HMAC-SHA-512-256 with a
/// pre-shared key, libsodium), with a CRC-32 of header and payload against corruption. A session
/// handshake (Hello, Welcome) binds every packet to one vehicle start and one session, so that a
/// recorded packet replayed later or in another session is rejected. Encoding and decoding never
/// allocate; the filters drop unauthenticated, stale, duplicate, out-of-order and corrupt packets
/// and count each reason.

#include <array>
#include <cstddef>
#include <cstdint>

namespace holoplan::executor {

constexpr std::uint32_t kProtocolMagic = 0x4E4C5048;  ///< "HPLN" read as little-endian bytes
constexpr std::uint16_t kProtocolVersion = 4;
constexpr std::size_t kHeaderSize = 32;
constexpr std::size_t kTagSize = 32;         ///< HMAC-SHA-512-256 tag after the payload
constexpr std::size_t kKeySize = 32;         ///< pre-shared key
constexpr std::size_t kMaxPacketSize = 160;  ///< every packet fits; receive buffers use this size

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
  Hello = 11,           ///< executor -> vehicle: asks for a session, with the executor's fresh nonce
  Welcome = 12,         ///< vehicle -> executor: the session granted, the nonce echoed, the vehicle's link nonce
  ObstacleTrack = 13,   ///< vehicle -> executor: one tracked obstacle within sensor range (or its leaving)
};
/// Hello and Welcome are the handshake: their tags do not cover the link nonce (not known yet).
constexpr bool is_handshake(MessageType t) { return t == MessageType::Hello || t == MessageType::Welcome; }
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

/// Shapes of a tracked obstacle.
enum class ObstacleShape : std::uint8_t { Disc = 1, Box = 2 };
/// ObstaclePayload::flags: the track left the sensor's range (the tracker no longer follows it).
constexpr std::uint8_t kObstacleGone = 1u << 0;

/// One tracked obstacle (world frame) as a safety scanner's tracker reports it: a person as a disc
/// with its velocity, a box as a rectangle. Values are unchecked on the wire: a receiver drops a
/// report with a non-finite value, an unknown shape or a negative size.
struct ObstaclePayload {
  std::uint64_t sim_time_ns = 0;   ///< time of the detection (vehicle clock)
  std::uint32_t track_id = 0;      ///< stable per obstacle
  std::uint8_t shape = static_cast<std::uint8_t>(ObstacleShape::Disc);
  std::uint8_t flags = 0;          ///< kObstacleGone
  std::uint16_t frame_tracks = 0;  ///< how many tracks the tracker's frame holds
  double x = 0, y = 0;             ///< m: centre
  double vx = 0, vy = 0;           ///< m/s
  double radius = 0;               ///< m (Disc)
  double length = 0, width = 0;    ///< m, along theta and across (Box)
  double theta = 0;                ///< rad (Box)
  double sigma = 0;                ///< m: 1-sigma of the position
};

/// Hello: the executor's random nonce, echoed by the Welcome that answers it.
struct HelloPayload {
  std::uint64_t nonce = 0;
};

/// Welcome (header.session is the session granted): the Hello's nonce and the vehicle's link nonce
/// (random per vehicle start; every later tag both ways covers it).
struct WelcomePayload {
  std::uint64_t nonce = 0;
  std::uint64_t link_nonce = 0;
};

/// A decoded packet: header plus the payload that its type selects.
struct Message {
  Header header;
  CommandPayload command;      ///< valid when header.type == Command
  TelemetryPayload telemetry;  ///< Telemetry
  StepPayload step;            ///< Step
  PosePayload pose;            ///< PoseMeasurement and GroundTruth
  ResetPayload reset;          ///< Reset
  HelloPayload hello;          ///< Hello
  WelcomePayload welcome;      ///< Welcome
  ObstaclePayload obstacle;    ///< ObstacleTrack
};

/// A pre-shared 32-byte key, or none: then the link is insecure (tags are sent as zeros and never
/// checked). The HMAC's keyed state is computed once here, so that a packet costs no key setup.
class LinkKey {
 public:
  LinkKey() = default;  ///< insecure
  explicit LinkKey(const std::array<std::uint8_t, kKeySize>& bytes);
  static LinkKey generate();  ///< a new random key (libsodium's generator)
  bool secure() const { return secure_; }
  const std::array<std::uint8_t, kKeySize>& bytes() const { return bytes_; }
  const unsigned char* keyed_state() const { return state_; }

 private:
  bool secure_ = false;
  std::array<std::uint8_t, kKeySize> bytes_{};
  alignas(16) unsigned char state_[416] = {};  // crypto_auth_hmacsha512256_state after init
};

/// Which end a packet comes from; every tag covers it, so that a packet reflected back to its
/// sender (say, the executor's own Heartbeat) does not verify there.
enum class LinkRole : std::uint8_t { Executor = 1, Vehicle = 2 };

/// What one end authenticates with: the key, the link nonce that every non-handshake tag covers
/// (the vehicle's, from its Welcome; 0 before it), and this end's role: encode() tags as this role,
/// decode() verifies as sent by the other.
struct LinkAuth {
  LinkKey key;
  std::uint64_t link_nonce = 0;
  LinkRole role = LinkRole::Executor;
  /// The other end's view of the same link.
  LinkAuth peer() const {
    return {key, link_nonce, role == LinkRole::Executor ? LinkRole::Vehicle : LinkRole::Executor};
  }
};
inline const LinkAuth kInsecureAuth{};

/// A random 64-bit value from libsodium's generator (nonces, session ids).
std::uint64_t random_u64();

/// Payload length of a type, bytes.
std::size_t payload_size(MessageType t);

using PacketBuffer = std::array<std::uint8_t, kMaxPacketSize>;

/// Writes header, payload of m.header.type and tag into buf; returns the packet length in bytes.
std::size_t encode(const Message& m, PacketBuffer& buf, const LinkAuth& auth = kInsecureAuth);

/// Why a packet was not accepted.
enum class DecodeStatus {
  Ok,
  TooShort,       ///< shorter than a header
  BadMagic,
  BadVersion,
  BadType,
  BadLength,      ///< payload length field disagrees with the type or the datagram size
  BadCrc,
  BadTag,         ///< the authentication tag does not verify (forged, wrong key, another link nonce)
};
const char* to_string(DecodeStatus s);

/// Parses and checks one datagram (magic, version, type, lengths, CRC, then the tag when auth's key
/// is secure). `out` is written only on Ok. Never allocates or throws.
DecodeStatus decode(const std::uint8_t* data, std::size_t size, Message& out, const LinkAuth& auth = kInsecureAuth);

/// CRC-32 (IEEE 802.3, reflected, as zlib's crc32).
std::uint32_t crc32(const std::uint8_t* data, std::size_t size);

/// Counts of dropped packets per reason.
struct DropCounters {
  std::uint64_t accepted = 0;
  std::uint64_t corrupt = 0;       ///< a DecodeStatus other than Ok, BadVersion and BadTag
  std::uint64_t bad_version = 0;   ///< another protocol version
  std::uint64_t unauthenticated = 0;  ///< BadTag: forged, another key, or another vehicle start
  std::uint64_t old_session = 0;   ///< authentic but of a session other than the current one (a replay)
  std::uint64_t wrong_source = 0;  ///< authentic, of the current session, from another address (a replay)
  std::uint64_t duplicate = 0;     ///< same sequence as the last accepted
  std::uint64_t out_of_order = 0;  ///< sequence below the last accepted
  std::uint64_t stale = 0;         ///< timestamp more than max_age behind the newest accepted
  std::uint64_t dropped() const {
    return corrupt + bad_version + unauthenticated + old_session + wrong_source + duplicate + out_of_order + stale;
  }
  /// Counts one failed decode under its reason.
  void count(DecodeStatus s);
  DropCounters& operator+=(const DropCounters& o);
};

enum class FilterVerdict { Accepted, Corrupt, Duplicate, OutOfOrder, Stale, Unauthenticated, OldSession };
const char* to_string(FilterVerdict v);

/// Receiver-side validation of one sender's stream: decodes, then accepts only packets whose sequence
/// increases and whose timestamp is not older than max_age_ns behind the newest accepted timestamp.
class PacketFilter {
 public:
  explicit PacketFilter(std::uint64_t max_age_ns = 200'000'000) : max_age_ns_(max_age_ns) {}

  /// Decodes `data` (insecure); on Accepted fills `out`. Counts every verdict.
  FilterVerdict accept(const std::uint8_t* data, std::size_t size, Message& out);
  /// The sequence and age checks of a decoded, authenticated message. Counts every verdict.
  FilterVerdict check(const Message& m);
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
  /// The sequence and age checks of a decoded, authenticated message, by its type's filter.
  FilterVerdict check(const Message& m);
  /// Sum over the message types.
  DropCounters counters() const;
  void reset();

 private:
  static constexpr int kTypes = 14;
  PacketFilter filters_[kTypes];
  std::uint64_t corrupt_ = 0, bad_version_ = 0;
};

/// Stamps headers for one sender: fixed session id, increasing sequence numbers.
class PacketStamper {
 public:
  explicit PacketStamper(std::uint32_t session) : session_(session) {}
  /// Fills m.header's session and next sequence, with the given timestamp and type.
  void stamp(Message& m, MessageType type, std::uint64_t timestamp_ns);
  std::uint32_t session() const { return session_; }
  void set_session(std::uint32_t session) { session_ = session; }

 private:
  std::uint32_t session_;
  std::uint32_t sequence_ = 0;
};

/// Verdict of an endpoint's gate on one datagram.
enum class LinkVerdict {
  Accepted,   ///< authentic, of the current session, fresh: act on it
  Handshake,  ///< a handshake packet, consumed by the gate (see each gate)
  Dropped,    ///< counted and to be ignored: never acted on, never answered
};

/// The vehicle's end of the link: authenticates every datagram, answers Hellos with a Welcome that
/// grants the next session number, and accepts only packets of the newest session granted that a
/// packet has used: a packet of an older session (a replay) is dropped, and a session starts only
/// with a packet the key authenticates, so a forged or replayed Hello resets nothing.
class VehicleLink {
 public:
  explicit VehicleLink(const LinkKey& key, std::uint64_t max_age_ns = 500'000'000);
  /// Accepted: `out` is the message. Handshake: a Hello was authenticated; welcome() encodes the
  /// answer, to be sent to this datagram's sender only. Dropped: counted. `source` names the
  /// sender's address (any fixed encoding): a session belongs to the address whose Hello it was
  /// granted to, so that a genuine packet replayed from elsewhere is dropped (`wrong_source`).
  LinkVerdict accept(const std::uint8_t* data, std::size_t size, Message& out, std::uint64_t source = 0);
  /// The Welcome for the last Hello (a fresh session number, bound to that Hello's source).
  std::size_t welcome(PacketBuffer& buf, PacketStamper& stamper, std::uint64_t timestamp_ns);
  /// For this end's own packets: the key and the link nonce.
  const LinkAuth& auth() const { return auth_; }
  std::uint32_t session() const { return session_; }  ///< 0 before the first accepted packet
  DecodeStatus last_status() const { return last_status_; }
  DropCounters counters() const;
  std::uint64_t hellos() const { return hellos_; }

 private:
  // The last few sessions granted and the source each was granted to (a Hello replayed by another
  // source must not take the session of the genuine one that came just before it).
  struct Grant {
    std::uint32_t session = 0;
    std::uint64_t source = 0;
  };
  static constexpr int kGrants = 8;
  LinkAuth auth_;
  PacketFilter filter_;
  DropCounters gate_drops_;
  DecodeStatus last_status_ = DecodeStatus::Ok;
  std::uint32_t session_ = 0, granted_ = 0;
  std::uint64_t source_ = 0;  // the current session's
  std::uint64_t hello_nonce_ = 0, hello_source_ = 0, hellos_ = 0;
  Grant grants_[kGrants];
};

/// The executor's end: sends Hellos with a fresh nonce until a Welcome that echoes it arrives, then
/// accepts only authentic packets of the session granted, each type through its own filter.
class ExecutorLink {
 public:
  explicit ExecutorLink(const LinkKey& key, std::uint64_t max_age_ns = 200'000'000);
  /// Fills m's Hello payload (the type is stamped by the caller).
  void hello(Message& m) const { m.hello.nonce = nonce_; }
  /// Accepted: `out` is the message. Handshake: the Welcome was taken (established() is now true).
  /// Dropped: counted.
  LinkVerdict accept(const std::uint8_t* data, std::size_t size, Message& out);
  /// accept() without the sequence and age checks: for the lock-step step-done Heartbeat, the
  /// simulation's clock, which must not be dropped behind a jitter-delayed telemetry it overtakes.
  LinkVerdict authenticate(const std::uint8_t* data, std::size_t size, Message& out);
  /// The sequence and age checks of an authenticated message (accept() = authenticate() + check()).
  FilterVerdict check(const Message& m) { return filter_.check(m); }
  bool established() const { return established_; }
  std::uint32_t session() const { return session_; }
  const LinkAuth& auth() const { return auth_; }
  DecodeStatus last_status() const { return last_status_; }
  DropCounters counters() const;

 private:
  LinkAuth auth_;
  StreamFilter filter_;
  DropCounters gate_drops_;
  DecodeStatus last_status_ = DecodeStatus::Ok;
  std::uint64_t nonce_;
  bool established_ = false;
  std::uint32_t session_ = 0;
};

}  // namespace holoplan::executor
