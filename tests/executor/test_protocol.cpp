// Wire format: round trips, strict validation, and the drop reasons of the packet filter.
#include "holoplan/executor/protocol.hpp"

#include <gtest/gtest.h>

#include <cstring>

namespace ex = holoplan::executor;

namespace {
ex::Message telemetry(std::uint32_t seq, std::uint64_t ts, std::uint32_t session = 42) {
  ex::Message m;
  m.header = {ex::MessageType::Telemetry, session, seq, ts};
  m.telemetry.sim_time_ns = ts;
  for (int i = 0; i < 4; ++i) {
    m.telemetry.encoder_counts[i] = -1000 * i + 7;
    m.telemetry.motor_velocity[i] = 0.5 * i - 1.25;
  }
  m.telemetry.status = ex::flag(ex::StatusFlag::WatchdogTripped) | ex::flag(ex::StatusFlag::LockStep);
  m.telemetry.last_command_sequence = seq - 1;
  return m;
}

using ex::encode;
}  // namespace

TEST(Protocol, Crc32MatchesTheStandardCheckValue) {
  const char* text = "123456789";
  EXPECT_EQ(ex::crc32(reinterpret_cast<const std::uint8_t*>(text), 9), 0xCBF43926u);
}

TEST(Protocol, HeaderIsLittleEndianWithTheDocumentedLayout) {
  ex::Message m;
  m.header = {ex::MessageType::Step, 0x01020304u, 0x0A0B0C0Du, 0x1122334455667788ull};
  m.step.dt_ns = 10'000'000;
  ex::PacketBuffer buf;
  const std::size_t n = encode(m, buf);
  ASSERT_EQ(n, ex::kHeaderSize + 8 + ex::kTagSize);
  EXPECT_EQ(std::memcmp(buf.data(), "HPLN", 4), 0);
  EXPECT_EQ(buf[4], 4);  // version
  EXPECT_EQ(buf[5], 0);
  EXPECT_EQ(buf[6], 7);  // type Step
  EXPECT_EQ(buf[8], 0x04);
  EXPECT_EQ(buf[12], 0x0D);
  EXPECT_EQ(buf[16], 0x88);
  EXPECT_EQ(buf[23], 0x11);
  EXPECT_EQ(buf[24], 8);  // payload length
}

TEST(Protocol, EveryMessageTypeRoundTrips) {
  for (int type = 1; type <= 13; ++type) {
    ex::Message m = telemetry(5, 123456789);
    m.header.type = static_cast<ex::MessageType>(type);
    for (int i = 0; i < 4; ++i) m.command.motor_velocity[i] = 1.5 * i - 2;
    m.step.dt_ns = 1'000'000;
    m.pose = {99, 1.25, -2.5, 3.0, 0.002, 0.01};
    m.reset = {4.5, -6.25, 0.75};
    m.hello.nonce = 0x1234567890ABCDEFull;
    m.welcome = {0xFEDCBA0987654321ull, 77};
    m.obstacle = {555, 9, 2, ex::kObstacleGone, 3, 1.5, -2.5, 0.25, -0.5, 0.3, 1.2, 0.8, 0.75, 0.02};
    ex::PacketBuffer buf;
    const std::size_t n = encode(m, buf);
    EXPECT_EQ(n, ex::kHeaderSize + ex::payload_size(m.header.type) + ex::kTagSize);
    ex::Message out;
    ASSERT_EQ(ex::decode(buf.data(), n, out), ex::DecodeStatus::Ok) << type;
    EXPECT_EQ(out.header.type, m.header.type);
    EXPECT_EQ(out.header.sequence, 5u);
    EXPECT_EQ(out.header.session, 42u);
    EXPECT_EQ(out.header.timestamp_ns, 123456789u);
    switch (m.header.type) {
      case ex::MessageType::Command:
        for (int i = 0; i < 4; ++i) EXPECT_EQ(out.command.motor_velocity[i], m.command.motor_velocity[i]);
        break;
      case ex::MessageType::Telemetry:
        for (int i = 0; i < 4; ++i) {
          EXPECT_EQ(out.telemetry.encoder_counts[i], m.telemetry.encoder_counts[i]);
          EXPECT_EQ(out.telemetry.motor_velocity[i], m.telemetry.motor_velocity[i]);
        }
        EXPECT_EQ(out.telemetry.status, m.telemetry.status);
        EXPECT_EQ(out.telemetry.last_command_sequence, 4u);
        break;
      case ex::MessageType::Step:
        EXPECT_EQ(out.step.dt_ns, 1'000'000u);
        break;
      case ex::MessageType::PoseMeasurement:
      case ex::MessageType::GroundTruth:
        EXPECT_EQ(out.pose.sim_time_ns, 99u);
        EXPECT_EQ(out.pose.x, 1.25);
        EXPECT_EQ(out.pose.y, -2.5);
        EXPECT_EQ(out.pose.theta, 3.0);
        EXPECT_EQ(out.pose.sigma_theta, 0.01);
        break;
      case ex::MessageType::Reset:
        EXPECT_EQ(ex::payload_size(m.header.type), 24u);
        EXPECT_EQ(out.reset.x, 4.5);
        EXPECT_EQ(out.reset.y, -6.25);
        EXPECT_EQ(out.reset.theta, 0.75);
        break;
      case ex::MessageType::Hello:
        EXPECT_EQ(out.hello.nonce, 0x1234567890ABCDEFull);
        break;
      case ex::MessageType::Welcome:
        EXPECT_EQ(out.welcome.nonce, 0xFEDCBA0987654321ull);
        EXPECT_EQ(out.welcome.link_nonce, 77u);
        break;
      case ex::MessageType::ObstacleTrack:
        EXPECT_EQ(ex::payload_size(m.header.type), 88u);
        EXPECT_LE(n, ex::kMaxPacketSize);
        EXPECT_EQ(out.obstacle.sim_time_ns, 555u);
        EXPECT_EQ(out.obstacle.track_id, 9u);
        EXPECT_EQ(out.obstacle.shape, 2);
        EXPECT_EQ(out.obstacle.flags, ex::kObstacleGone);
        EXPECT_EQ(out.obstacle.frame_tracks, 3);
        EXPECT_EQ(out.obstacle.x, 1.5);
        EXPECT_EQ(out.obstacle.vy, -0.5);
        EXPECT_EQ(out.obstacle.width, 0.8);
        EXPECT_EQ(out.obstacle.sigma, 0.02);
        break;
      default:
        break;
    }
  }
}

TEST(Protocol, CorruptPacketsAreRejectedWithTheirReason) {
  ex::PacketBuffer buf;
  const std::size_t n = encode(telemetry(1, 1), buf);
  ex::Message out;
  EXPECT_EQ(ex::decode(buf.data(), ex::kHeaderSize - 1, out), ex::DecodeStatus::TooShort);
  EXPECT_EQ(ex::decode(buf.data(), n - 1, out), ex::DecodeStatus::BadLength);
  auto with = [&](std::size_t at, std::uint8_t value) {
    ex::PacketBuffer b = buf;
    b[at] = value;
    return ex::decode(b.data(), n, out);
  };
  EXPECT_EQ(with(0, 'X'), ex::DecodeStatus::BadMagic);
  EXPECT_EQ(with(4, 1), ex::DecodeStatus::BadVersion);  // version 1 (before Reset) is not understood
  EXPECT_EQ(with(4, 2), ex::DecodeStatus::BadVersion);  // nor version 2 (no authentication)
  EXPECT_EQ(with(4, 3), ex::DecodeStatus::BadVersion);  // nor version 3 (no obstacle tracks)
  EXPECT_EQ(with(6, 0), ex::DecodeStatus::BadType);
  EXPECT_EQ(with(6, 14), ex::DecodeStatus::BadType);
  EXPECT_EQ(with(6, 200), ex::DecodeStatus::BadType);
  EXPECT_EQ(with(24, 79), ex::DecodeStatus::BadLength);
  // A flipped payload bit, a flipped header bit, a flipped CRC bit.
  EXPECT_EQ(with(50, buf[50] ^ 0x10), ex::DecodeStatus::BadCrc);
  EXPECT_EQ(with(13, buf[13] ^ 0x01), ex::DecodeStatus::BadCrc);
  EXPECT_EQ(with(29, buf[29] ^ 0x80), ex::DecodeStatus::BadCrc);
}

TEST(PacketFilter, DropsDuplicateOutOfOrderStaleAndCorruptPacketsAndCountsEach) {
  ex::PacketFilter filter(100'000'000);  // 100 ms
  ex::PacketBuffer buf;
  ex::Message out;
  auto feed = [&](const ex::Message& m) {
    const std::size_t n = encode(m, buf);
    return filter.accept(buf.data(), n, out);
  };
  EXPECT_EQ(feed(telemetry(10, 1'000'000'000)), ex::FilterVerdict::Accepted);
  EXPECT_EQ(out.header.sequence, 10u);
  EXPECT_EQ(feed(telemetry(10, 1'000'000'000)), ex::FilterVerdict::Duplicate);
  EXPECT_EQ(feed(telemetry(9, 1'001'000'000)), ex::FilterVerdict::OutOfOrder);
  EXPECT_EQ(feed(telemetry(11, 1'002'000'000)), ex::FilterVerdict::Accepted);
  // Sequence moves on, but the timestamp is 150 ms behind the newest accepted.
  EXPECT_EQ(feed(telemetry(12, 852'000'000)), ex::FilterVerdict::Stale);
  // A little older than the newest is fine (within max age).
  EXPECT_EQ(feed(telemetry(13, 950'000'000)), ex::FilterVerdict::Accepted);
  encode(telemetry(14, 1'003'000'000), buf);
  buf[40] ^= 0xFF;
  EXPECT_EQ(filter.accept(buf.data(), ex::kHeaderSize + 80 + ex::kTagSize, out), ex::FilterVerdict::Corrupt);
  const ex::DropCounters& c = filter.counters();
  EXPECT_EQ(c.accepted, 3u);
  EXPECT_EQ(c.duplicate, 1u);
  EXPECT_EQ(c.out_of_order, 1u);
  EXPECT_EQ(c.stale, 1u);
  EXPECT_EQ(c.corrupt, 1u);
  EXPECT_EQ(c.dropped(), 4u);
}

TEST(PacketFilter, ANewSessionStartsAfresh) {
  ex::PacketFilter filter;
  ex::PacketBuffer buf;
  ex::Message out;
  std::size_t n = encode(telemetry(500, 5'000'000'000, 1), buf);
  EXPECT_EQ(filter.accept(buf.data(), n, out), ex::FilterVerdict::Accepted);
  // The executor restarted: new session id, sequence from 1, clock from 0.
  n = encode(telemetry(1, 1000, 2), buf);
  EXPECT_EQ(filter.accept(buf.data(), n, out), ex::FilterVerdict::Accepted);
  n = encode(telemetry(2, 2000, 2), buf);
  EXPECT_EQ(filter.accept(buf.data(), n, out), ex::FilterVerdict::Accepted);
}

TEST(StreamFilter, OrdersEachMessageTypeOnItsOwn) {
  ex::StreamFilter filter;
  ex::PacketBuffer buf;
  ex::Message out;
  ex::Message truth = telemetry(8, 100);
  truth.header.type = ex::MessageType::GroundTruth;
  std::size_t n = encode(truth, buf);
  EXPECT_EQ(filter.accept(buf.data(), n, out), ex::FilterVerdict::Accepted);
  // Telemetry 7 was sent before GroundTruth 8 but arrived after it: still the newest telemetry.
  n = encode(telemetry(7, 90), buf);
  EXPECT_EQ(filter.accept(buf.data(), n, out), ex::FilterVerdict::Accepted);
  n = encode(telemetry(6, 80), buf);
  EXPECT_EQ(filter.accept(buf.data(), n, out), ex::FilterVerdict::OutOfOrder);
  EXPECT_EQ(filter.counters().accepted, 2u);
  EXPECT_EQ(filter.counters().out_of_order, 1u);
}

TEST(PacketStamper, SequencesIncreaseFromOne) {
  ex::PacketStamper s(77);
  ex::Message m;
  s.stamp(m, ex::MessageType::Command, 5);
  EXPECT_EQ(m.header.sequence, 1u);
  EXPECT_EQ(m.header.session, 77u);
  s.stamp(m, ex::MessageType::Heartbeat, 6);
  EXPECT_EQ(m.header.sequence, 2u);
  EXPECT_EQ(m.header.type, ex::MessageType::Heartbeat);
}
