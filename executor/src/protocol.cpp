#include "holoplan/executor/protocol.hpp"

#include <sodium.h>

#include <cstring>
#include <stdexcept>

namespace holoplan::executor {
namespace {

// Byte offsets of the header fields (docs/protocol.md).
constexpr std::size_t kOffMagic = 0, kOffVersion = 4, kOffType = 6, kOffSession = 8, kOffSequence = 12,
                      kOffTimestamp = 16, kOffLength = 24, kOffReserved = 26, kOffCrc = 28;

constexpr std::array<std::uint32_t, 256> make_crc_table() {
  std::array<std::uint32_t, 256> table{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    table[i] = c;
  }
  return table;
}
constexpr std::array<std::uint32_t, 256> kCrcTable = make_crc_table();

// Little-endian writers and readers, independent of the host's byte order.
struct Writer {
  std::uint8_t* p;
  void u16(std::uint16_t v) {
    for (int i = 0; i < 2; ++i) *p++ = static_cast<std::uint8_t>(v >> (8 * i));
  }
  void u32(std::uint32_t v) {
    for (int i = 0; i < 4; ++i) *p++ = static_cast<std::uint8_t>(v >> (8 * i));
  }
  void u64(std::uint64_t v) {
    for (int i = 0; i < 8; ++i) *p++ = static_cast<std::uint8_t>(v >> (8 * i));
  }
  void i64(std::int64_t v) { u64(static_cast<std::uint64_t>(v)); }
  void f64(double v) {
    std::uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    u64(bits);
  }
};

struct Reader {
  const std::uint8_t* p;
  std::uint16_t u16() {
    std::uint16_t v = 0;
    for (int i = 0; i < 2; ++i) v |= static_cast<std::uint16_t>(*p++) << (8 * i);
    return v;
  }
  std::uint32_t u32() {
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(*p++) << (8 * i);
    return v;
  }
  std::uint64_t u64() {
    std::uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v |= static_cast<std::uint64_t>(*p++) << (8 * i);
    return v;
  }
  std::int64_t i64() { return static_cast<std::int64_t>(u64()); }
  double f64() {
    const std::uint64_t bits = u64();
    double v;
    std::memcpy(&v, &bits, sizeof v);
    return v;
  }
};

bool known_type(std::uint16_t t) { return t >= 1 && t <= 13; }

static_assert(sizeof(crypto_auth_hmacsha512256_state) <= 416, "LinkKey::state_ holds the HMAC state");
static_assert(crypto_auth_hmacsha512256_BYTES == kTagSize && crypto_auth_hmacsha512256_KEYBYTES == kKeySize);

void init_sodium() {
  if (sodium_init() < 0) throw std::runtime_error("libsodium could not be initialised");
}

// The tag of header + payload (CRC field filled in) under the key, covering the sender's role and,
// for every non-handshake packet, the link nonce: a packet of another vehicle start, or one
// reflected back to its sender, does not verify.
void compute_tag(const LinkAuth& auth, LinkRole sender, const std::uint8_t* packet, std::size_t size, MessageType type,
                 std::uint8_t* tag) {
  crypto_auth_hmacsha512256_state st;
  std::memcpy(&st, auth.key.keyed_state(), sizeof st);
  std::uint8_t context[9];
  Writer w{context};
  w.u64(is_handshake(type) ? 0 : auth.link_nonce);
  context[8] = static_cast<std::uint8_t>(sender);
  crypto_auth_hmacsha512256_update(&st, context, sizeof context);
  crypto_auth_hmacsha512256_update(&st, packet, size);
  crypto_auth_hmacsha512256_final(&st, tag);
  sodium_memzero(&st, sizeof st);
}

}  // namespace

LinkKey::LinkKey(const std::array<std::uint8_t, kKeySize>& bytes) : secure_(true), bytes_(bytes) {
  init_sodium();
  crypto_auth_hmacsha512256_state st;
  crypto_auth_hmacsha512256_init(&st, bytes_.data(), bytes_.size());
  std::memcpy(state_, &st, sizeof st);
  sodium_memzero(&st, sizeof st);
}

LinkKey LinkKey::generate() {
  init_sodium();
  std::array<std::uint8_t, kKeySize> bytes;
  crypto_auth_hmacsha512256_keygen(bytes.data());
  LinkKey key(bytes);
  sodium_memzero(bytes.data(), bytes.size());
  return key;
}

std::uint64_t random_u64() {
  init_sodium();
  std::uint64_t v;
  randombytes_buf(&v, sizeof v);
  return v;
}

void DropCounters::count(DecodeStatus s) {
  if (s == DecodeStatus::BadVersion) {
    ++bad_version;
  } else if (s == DecodeStatus::BadTag) {
    ++unauthenticated;
  } else if (s != DecodeStatus::Ok) {
    ++corrupt;
  }
}

DropCounters& DropCounters::operator+=(const DropCounters& o) {
  accepted += o.accepted;
  corrupt += o.corrupt;
  bad_version += o.bad_version;
  unauthenticated += o.unauthenticated;
  old_session += o.old_session;
  wrong_source += o.wrong_source;
  duplicate += o.duplicate;
  out_of_order += o.out_of_order;
  stale += o.stale;
  return *this;
}

const char* to_string(MessageType t) {
  switch (t) {
    case MessageType::Command: return "command";
    case MessageType::Telemetry: return "telemetry";
    case MessageType::Stop: return "stop";
    case MessageType::EStop: return "estop";
    case MessageType::ClearEStop: return "clear_estop";
    case MessageType::Heartbeat: return "heartbeat";
    case MessageType::Step: return "step";
    case MessageType::PoseMeasurement: return "pose_measurement";
    case MessageType::GroundTruth: return "ground_truth";
    case MessageType::Reset: return "reset";
    case MessageType::Hello: return "hello";
    case MessageType::Welcome: return "welcome";
    case MessageType::ObstacleTrack: return "obstacle_track";
  }
  return "unknown";
}

const char* to_string(DecodeStatus s) {
  switch (s) {
    case DecodeStatus::Ok: return "ok";
    case DecodeStatus::TooShort: return "too_short";
    case DecodeStatus::BadMagic: return "bad_magic";
    case DecodeStatus::BadVersion: return "bad_version";
    case DecodeStatus::BadType: return "bad_type";
    case DecodeStatus::BadLength: return "bad_length";
    case DecodeStatus::BadCrc: return "bad_crc";
    case DecodeStatus::BadTag: return "bad_tag";
  }
  return "unknown";
}

const char* to_string(FilterVerdict v) {
  switch (v) {
    case FilterVerdict::Accepted: return "accepted";
    case FilterVerdict::Corrupt: return "corrupt";
    case FilterVerdict::Duplicate: return "duplicate";
    case FilterVerdict::OutOfOrder: return "out_of_order";
    case FilterVerdict::Stale: return "stale";
    case FilterVerdict::Unauthenticated: return "unauthenticated";
    case FilterVerdict::OldSession: return "old_session";
  }
  return "unknown";
}

std::size_t payload_size(MessageType t) {
  switch (t) {
    case MessageType::Command: return 32;
    case MessageType::Telemetry: return 80;
    case MessageType::Step: return 8;
    case MessageType::PoseMeasurement:
    case MessageType::GroundTruth: return 48;
    case MessageType::Reset: return 24;
    case MessageType::Hello: return 8;
    case MessageType::Welcome: return 16;
    case MessageType::ObstacleTrack: return 88;
    default: return 0;
  }
}

std::uint32_t crc32(const std::uint8_t* data, std::size_t size) {
  std::uint32_t c = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < size; ++i) c = kCrcTable[(c ^ data[i]) & 0xFFu] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

std::size_t encode(const Message& m, PacketBuffer& buf, const LinkAuth& auth) {
  const std::size_t payload = payload_size(m.header.type);
  Writer w{buf.data()};
  w.u32(kProtocolMagic);
  w.u16(kProtocolVersion);
  w.u16(static_cast<std::uint16_t>(m.header.type));
  w.u32(m.header.session);
  w.u32(m.header.sequence);
  w.u64(m.header.timestamp_ns);
  w.u16(static_cast<std::uint16_t>(payload));
  w.u16(0);  // reserved
  w.u32(0);  // CRC placeholder
  switch (m.header.type) {
    case MessageType::Command:
      for (double v : m.command.motor_velocity) w.f64(v);
      break;
    case MessageType::Telemetry:
      w.u64(m.telemetry.sim_time_ns);
      for (std::int64_t c : m.telemetry.encoder_counts) w.i64(c);
      for (double v : m.telemetry.motor_velocity) w.f64(v);
      w.u32(m.telemetry.status);
      w.u32(m.telemetry.last_command_sequence);
      break;
    case MessageType::Step:
      w.u64(m.step.dt_ns);
      break;
    case MessageType::PoseMeasurement:
    case MessageType::GroundTruth:
      w.u64(m.pose.sim_time_ns);
      w.f64(m.pose.x);
      w.f64(m.pose.y);
      w.f64(m.pose.theta);
      w.f64(m.pose.sigma_xy);
      w.f64(m.pose.sigma_theta);
      break;
    case MessageType::Reset:
      w.f64(m.reset.x);
      w.f64(m.reset.y);
      w.f64(m.reset.theta);
      break;
    case MessageType::Hello:
      w.u64(m.hello.nonce);
      break;
    case MessageType::Welcome:
      w.u64(m.welcome.nonce);
      w.u64(m.welcome.link_nonce);
      break;
    case MessageType::ObstacleTrack: {
      const ObstaclePayload& o = m.obstacle;
      w.u64(o.sim_time_ns);
      w.u32(o.track_id);
      *w.p++ = o.shape;
      *w.p++ = o.flags;
      w.u16(o.frame_tracks);
      for (double v : {o.x, o.y, o.vx, o.vy, o.radius, o.length, o.width, o.theta, o.sigma}) w.f64(v);
      break;
    }
    default:
      break;
  }
  const std::size_t size = kHeaderSize + payload;
  Writer crc{buf.data() + kOffCrc};
  crc.u32(crc32(buf.data(), size));
  std::uint8_t* tag = buf.data() + size;
  if (auth.key.secure()) {
    compute_tag(auth, auth.role, buf.data(), size, m.header.type, tag);
  } else {
    std::memset(tag, 0, kTagSize);
  }
  return size + kTagSize;
}

DecodeStatus decode(const std::uint8_t* data, std::size_t size, Message& out, const LinkAuth& auth) {
  if (size < kHeaderSize) return DecodeStatus::TooShort;
  Reader r{data};
  if (r.u32() != kProtocolMagic) return DecodeStatus::BadMagic;
  if (r.u16() != kProtocolVersion) return DecodeStatus::BadVersion;
  const std::uint16_t type = r.u16();
  if (!known_type(type)) return DecodeStatus::BadType;
  Header h;
  h.type = static_cast<MessageType>(type);
  h.session = r.u32();
  h.sequence = r.u32();
  h.timestamp_ns = r.u64();
  const std::uint16_t length = r.u16();
  const std::uint16_t reserved = r.u16();
  const std::uint32_t crc = r.u32();
  if (length != payload_size(h.type) || size != kHeaderSize + length + kTagSize || reserved != 0)
    return DecodeStatus::BadLength;
  const std::size_t body = kHeaderSize + length;
  // CRC over header and payload with the CRC field taken as zero.
  std::uint32_t c = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < body; ++i) {
    const std::uint8_t byte = (i >= kOffCrc && i < kOffCrc + 4) ? 0 : data[i];
    c = kCrcTable[(c ^ byte) & 0xFFu] ^ (c >> 8);
  }
  if ((c ^ 0xFFFFFFFFu) != crc) return DecodeStatus::BadCrc;
  if (auth.key.secure()) {
    std::uint8_t tag[kTagSize];
    compute_tag(auth, auth.peer().role, data, body, h.type, tag);
    if (crypto_verify_32(tag, data + body) != 0) return DecodeStatus::BadTag;
  }

  out.header = h;
  switch (h.type) {
    case MessageType::Command:
      for (double& v : out.command.motor_velocity) v = r.f64();
      break;
    case MessageType::Telemetry:
      out.telemetry.sim_time_ns = r.u64();
      for (std::int64_t& c2 : out.telemetry.encoder_counts) c2 = r.i64();
      for (double& v : out.telemetry.motor_velocity) v = r.f64();
      out.telemetry.status = r.u32();
      out.telemetry.last_command_sequence = r.u32();
      break;
    case MessageType::Step:
      out.step.dt_ns = r.u64();
      break;
    case MessageType::PoseMeasurement:
    case MessageType::GroundTruth:
      out.pose.sim_time_ns = r.u64();
      out.pose.x = r.f64();
      out.pose.y = r.f64();
      out.pose.theta = r.f64();
      out.pose.sigma_xy = r.f64();
      out.pose.sigma_theta = r.f64();
      break;
    case MessageType::Reset:
      out.reset.x = r.f64();
      out.reset.y = r.f64();
      out.reset.theta = r.f64();
      break;
    case MessageType::Hello:
      out.hello.nonce = r.u64();
      break;
    case MessageType::Welcome:
      out.welcome.nonce = r.u64();
      out.welcome.link_nonce = r.u64();
      break;
    case MessageType::ObstacleTrack: {
      ObstaclePayload& o = out.obstacle;
      o.sim_time_ns = r.u64();
      o.track_id = r.u32();
      o.shape = *r.p++;
      o.flags = *r.p++;
      o.frame_tracks = r.u16();
      for (double* v : {&o.x, &o.y, &o.vx, &o.vy, &o.radius, &o.length, &o.width, &o.theta, &o.sigma}) *v = r.f64();
      break;
    }
    default:
      break;
  }
  return DecodeStatus::Ok;
}

FilterVerdict PacketFilter::accept(const std::uint8_t* data, std::size_t size, Message& out) {
  Message m;
  const DecodeStatus status = decode(data, size, m);
  if (status != DecodeStatus::Ok) {
    counters_.count(status);
    return FilterVerdict::Corrupt;
  }
  const FilterVerdict v = check(m);
  if (v == FilterVerdict::Accepted) out = m;
  return v;
}

FilterVerdict PacketFilter::check(const Message& m) {
  const Header& h = m.header;
  const bool new_session = !have_last_ || h.session != session_;
  if (!new_session) {
    if (h.sequence == last_sequence_) {
      ++counters_.duplicate;
      return FilterVerdict::Duplicate;
    }
    if (h.sequence < last_sequence_) {
      ++counters_.out_of_order;
      return FilterVerdict::OutOfOrder;
    }
    if (h.timestamp_ns + max_age_ns_ < newest_timestamp_ns_) {
      ++counters_.stale;
      return FilterVerdict::Stale;
    }
  }
  if (new_session || h.timestamp_ns > newest_timestamp_ns_) newest_timestamp_ns_ = h.timestamp_ns;
  have_last_ = true;
  session_ = h.session;
  last_sequence_ = h.sequence;
  ++counters_.accepted;
  return FilterVerdict::Accepted;
}

void PacketFilter::reset() {
  have_last_ = false;
  newest_timestamp_ns_ = 0;
}

StreamFilter::StreamFilter(std::uint64_t max_age_ns) {
  for (PacketFilter& f : filters_) f = PacketFilter(max_age_ns);
}

FilterVerdict StreamFilter::accept(const std::uint8_t* data, std::size_t size, Message& out) {
  Message peek;
  const DecodeStatus status = decode(data, size, peek);
  if (status != DecodeStatus::Ok) {
    if (status == DecodeStatus::BadVersion) {
      ++bad_version_;
    } else {
      ++corrupt_;
    }
    return FilterVerdict::Corrupt;
  }
  const FilterVerdict v = check(peek);
  if (v == FilterVerdict::Accepted) out = peek;
  return v;
}

FilterVerdict StreamFilter::check(const Message& m) {
  return filters_[static_cast<int>(m.header.type) % kTypes].check(m);
}

DropCounters StreamFilter::counters() const {
  DropCounters sum;
  sum.corrupt = corrupt_;
  sum.bad_version = bad_version_;
  for (const PacketFilter& f : filters_) sum += f.counters();
  return sum;
}

void StreamFilter::reset() {
  for (PacketFilter& f : filters_) f.reset();
}

void PacketStamper::stamp(Message& m, MessageType type, std::uint64_t timestamp_ns) {
  m.header.type = type;
  m.header.session = session_;
  m.header.sequence = ++sequence_;
  m.header.timestamp_ns = timestamp_ns;
}

VehicleLink::VehicleLink(const LinkKey& key, std::uint64_t max_age_ns) : filter_(max_age_ns) {
  auth_.key = key;
  auth_.link_nonce = random_u64();
  auth_.role = LinkRole::Vehicle;
}

LinkVerdict VehicleLink::accept(const std::uint8_t* data, std::size_t size, Message& out, std::uint64_t source) {
  Message m;
  last_status_ = decode(data, size, m, auth_);
  if (last_status_ != DecodeStatus::Ok) {
    gate_drops_.count(last_status_);
    return LinkVerdict::Dropped;
  }
  const MessageType type = m.header.type;
  if (type == MessageType::Hello) {
    // Authentic but perhaps replayed: it changes no state but the nonce the next Welcome echoes.
    hello_nonce_ = m.hello.nonce;
    hello_source_ = source;
    ++hellos_;
    return LinkVerdict::Handshake;
  }
  if (type == MessageType::Welcome || type == MessageType::Telemetry || type == MessageType::PoseMeasurement ||
      type == MessageType::GroundTruth || type == MessageType::ObstacleTrack) {
    ++gate_drops_.corrupt;  // the vehicle's own kinds of packet: not for it
    return LinkVerdict::Dropped;
  }
  // Sessions are granted in increasing order: an older one is a replay, an ungranted one is not ours.
  const std::uint32_t s = m.header.session;
  if (s == 0 || s < session_ || s > granted_) {
    ++gate_drops_.old_session;
    return LinkVerdict::Dropped;
  }
  if (s == session_ && source != source_) {
    ++gate_drops_.wrong_source;
    return LinkVerdict::Dropped;
  }
  if (s > session_) {
    const Grant* grant = nullptr;
    for (const Grant& g : grants_)
      if (g.session == s) grant = &g;
    if (!grant || grant->source != source) {  // not granted to this sender (or granted too long ago)
      ++gate_drops_.wrong_source;
      return LinkVerdict::Dropped;
    }
    session_ = s;
    source_ = source;
    filter_.reset();
  }
  if (filter_.check(m) != FilterVerdict::Accepted) return LinkVerdict::Dropped;
  out = m;
  return LinkVerdict::Accepted;
}

std::size_t VehicleLink::welcome(PacketBuffer& buf, PacketStamper& stamper, std::uint64_t timestamp_ns) {
  Message m;
  stamper.stamp(m, MessageType::Welcome, timestamp_ns);
  m.header.session = ++granted_;
  grants_[granted_ % kGrants] = {granted_, hello_source_};
  m.welcome.nonce = hello_nonce_;
  m.welcome.link_nonce = auth_.link_nonce;
  return encode(m, buf, auth_);
}

DropCounters VehicleLink::counters() const {
  DropCounters c = filter_.counters();
  c += gate_drops_;
  return c;
}

ExecutorLink::ExecutorLink(const LinkKey& key, std::uint64_t max_age_ns) : filter_(max_age_ns), nonce_(random_u64()) {
  auth_.key = key;
}

LinkVerdict ExecutorLink::accept(const std::uint8_t* data, std::size_t size, Message& out) {
  Message m;
  const LinkVerdict v = authenticate(data, size, m);
  if (v != LinkVerdict::Accepted) return v;
  if (filter_.check(m) != FilterVerdict::Accepted) return LinkVerdict::Dropped;
  out = m;
  return LinkVerdict::Accepted;
}

LinkVerdict ExecutorLink::authenticate(const std::uint8_t* data, std::size_t size, Message& out) {
  Message m;
  last_status_ = decode(data, size, m, auth_);
  if (last_status_ != DecodeStatus::Ok) {
    gate_drops_.count(last_status_);
    return LinkVerdict::Dropped;
  }
  if (m.header.type == MessageType::Welcome) {
    // Only the answer to this executor's own Hello (its nonce is fresh): an old Welcome is a replay.
    if (established_ || m.welcome.nonce != nonce_ || m.header.session == 0) {
      ++gate_drops_.old_session;
      return LinkVerdict::Dropped;
    }
    established_ = true;
    session_ = m.header.session;
    auth_.link_nonce = m.welcome.link_nonce;
    return LinkVerdict::Handshake;
  }
  if (m.header.type == MessageType::Hello || !established_ || m.header.session != session_) {
    ++gate_drops_.old_session;
    return LinkVerdict::Dropped;
  }
  out = m;
  return LinkVerdict::Accepted;
}

DropCounters ExecutorLink::counters() const {
  DropCounters c = filter_.counters();
  c += gate_drops_;
  return c;
}

}  // namespace holoplan::executor
