// The authenticated link (protocol version 4): tags, the session handshake, the replay window, and
// a simulator that neither moves nor answers for forged or replayed packets.
#include "holoplan/executor/link_key.hpp"
#include "holoplan/executor/protocol.hpp"
#include "holoplan/executor/simulator.hpp"
#include "holoplan/kinematics/vehicle.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <random>
#include <string>
#include <sys/stat.h>
#include <thread>
#include <unistd.h>
#include <vector>

namespace ex = holoplan::executor;
namespace kin = holoplan::kinematics;

namespace {

kin::Vehicle prototype() {
  return kin::load_vehicle_file(std::string(HOLOPLAN_SOURCE_DIR) + "/vehicles/west-asada-prototype.yaml");
}

// A fresh folder per test, so that ctest -j cannot collide.
std::string temp_dir(const std::string& name) {
  std::string pattern = ::testing::TempDir() + "link_auth_" + name + "_XXXXXX";
  if (!::mkdtemp(pattern.data())) return {};
  return pattern;
}

ex::Message command(std::uint32_t session, std::uint32_t seq, std::uint64_t ts, double w = 10) {
  ex::Message m;
  m.header = {ex::MessageType::Command, session, seq, ts};
  for (double& v : m.command.motor_velocity) v = w;
  return m;
}

struct Bytes {
  ex::PacketBuffer buf{};
  std::size_t size = 0;
};

Bytes encoded(const ex::Message& m, const ex::LinkAuth& auth) {
  Bytes b;
  b.size = ex::encode(m, b.buf, auth);
  return b;
}

// The executor's side of the handshake against a VehicleLink, in memory.
std::uint32_t handshake(ex::VehicleLink& vehicle, ex::ExecutorLink& executor) {
  ex::Message hello;
  executor.hello(hello);
  hello.header = {ex::MessageType::Hello, 0, 1, 0};
  const Bytes h = encoded(hello, executor.auth());
  ex::Message out;
  EXPECT_EQ(vehicle.accept(h.buf.data(), h.size, out), ex::LinkVerdict::Handshake);
  ex::PacketStamper stamper(0);
  Bytes w;
  w.size = vehicle.welcome(w.buf, stamper, 0);
  EXPECT_EQ(executor.accept(w.buf.data(), w.size, out), ex::LinkVerdict::Handshake);
  EXPECT_TRUE(executor.established());
  return executor.session();
}

}  // namespace

TEST(LinkAuth, TagsVerifyOnlyWithTheKeyAndTheLinkNonce) {
  const ex::LinkAuth a{ex::LinkKey::generate(), 99};
  const ex::Message m = command(1, 1, 1000);
  const Bytes b = encoded(m, a);
  ASSERT_EQ(b.size, ex::kHeaderSize + 32 + ex::kTagSize);
  const ex::LinkAuth vehicle = a.peer();  // the receiving end
  ex::Message out;
  EXPECT_EQ(ex::decode(b.buf.data(), b.size, out, vehicle), ex::DecodeStatus::Ok);
  // Another key; the right key but another vehicle start (link nonce); no tag at all (zeros); the
  // packet reflected back to its sender.
  EXPECT_EQ(ex::decode(b.buf.data(), b.size, out, ex::LinkAuth{ex::LinkKey::generate(), 99}.peer()), ex::DecodeStatus::BadTag);
  EXPECT_EQ(ex::decode(b.buf.data(), b.size, out, ex::LinkAuth{a.key, 100}.peer()), ex::DecodeStatus::BadTag);
  const Bytes plain = encoded(m, ex::kInsecureAuth);
  EXPECT_EQ(ex::decode(plain.buf.data(), plain.size, out, vehicle), ex::DecodeStatus::BadTag);
  EXPECT_EQ(ex::decode(b.buf.data(), b.size, out, a), ex::DecodeStatus::BadTag);
  // One flipped tag bit; a payload change with the CRC recomputed (a valid CRC but a wrong MAC).
  Bytes flipped = b;
  flipped.buf[b.size - 1] ^= 1;
  EXPECT_EQ(ex::decode(flipped.buf.data(), flipped.size, out, vehicle), ex::DecodeStatus::BadTag);
  ex::Message faster = m;
  faster.command.motor_velocity[0] = 30;
  Bytes forged = encoded(faster, ex::kInsecureAuth);
  std::copy(b.buf.begin() + ex::kHeaderSize + 32, b.buf.begin() + b.size, forged.buf.begin() + ex::kHeaderSize + 32);
  EXPECT_EQ(ex::decode(forged.buf.data(), forged.size, out, vehicle), ex::DecodeStatus::BadTag);
}

// A genuine packet of the current session replayed from another address, and a session that a
// replayed Hello from another address was granted, are not taken: the peer cannot be stolen.
TEST(LinkAuth, ASessionBelongsToTheAddressItWasGrantedTo) {
  const ex::LinkKey key = ex::LinkKey::generate();
  ex::VehicleLink vehicle(key);
  ex::ExecutorLink executor(key);
  constexpr std::uint64_t kExecutor = 1, kAttacker = 2;
  ex::Message hello;
  executor.hello(hello);
  hello.header = {ex::MessageType::Hello, 0, 1, 0};
  const Bytes h = encoded(hello, executor.auth());
  ex::Message out;
  ASSERT_EQ(vehicle.accept(h.buf.data(), h.size, out, kExecutor), ex::LinkVerdict::Handshake);
  ex::PacketStamper stamper(0);
  Bytes w;
  w.size = vehicle.welcome(w.buf, stamper, 0);
  // The attacker replays the Hello at once: a second grant, bound to the attacker.
  ASSERT_EQ(vehicle.accept(h.buf.data(), h.size, out, kAttacker), ex::LinkVerdict::Handshake);
  Bytes w2;
  w2.size = vehicle.welcome(w2.buf, stamper, 0);
  ASSERT_EQ(executor.accept(w.buf.data(), w.size, out), ex::LinkVerdict::Handshake);
  const std::uint32_t s = executor.session();
  const Bytes c1 = encoded(command(s, 1, 1'000'000), executor.auth());
  const Bytes c2 = encoded(command(s, 2, 2'000'000), executor.auth());
  // The first packet of the session, replayed by the attacker before the executor's arrives.
  EXPECT_EQ(vehicle.accept(c1.buf.data(), c1.size, out, kAttacker), ex::LinkVerdict::Dropped);
  EXPECT_EQ(vehicle.accept(c1.buf.data(), c1.size, out, kExecutor), ex::LinkVerdict::Accepted);
  // A later one the vehicle has not seen yet (the link lost it), replayed from elsewhere.
  EXPECT_EQ(vehicle.accept(c2.buf.data(), c2.size, out, kAttacker), ex::LinkVerdict::Dropped);
  EXPECT_EQ(vehicle.accept(c2.buf.data(), c2.size, out, kExecutor), ex::LinkVerdict::Accepted);
  EXPECT_EQ(vehicle.counters().wrong_source, 2u);
}

TEST(LinkAuth, ReplaysInTheSameAndInANewSessionAreRejected) {
  const ex::LinkKey key = ex::LinkKey::generate();
  ex::VehicleLink vehicle(key);
  ex::ExecutorLink first(key);
  const std::uint32_t s1 = handshake(vehicle, first);
  ex::Message out;
  const Bytes c1 = encoded(command(s1, 1, 1'000'000), first.auth());
  const Bytes c2 = encoded(command(s1, 2, 2'000'000), first.auth());
  EXPECT_EQ(vehicle.accept(c1.buf.data(), c1.size, out), ex::LinkVerdict::Accepted);
  EXPECT_EQ(vehicle.accept(c2.buf.data(), c2.size, out), ex::LinkVerdict::Accepted);
  // The same session: a recorded packet played again, or one older than the newest.
  EXPECT_EQ(vehicle.accept(c2.buf.data(), c2.size, out), ex::LinkVerdict::Dropped);
  EXPECT_EQ(vehicle.accept(c1.buf.data(), c1.size, out), ex::LinkVerdict::Dropped);
  // A new executor takes over; the first session's packets are replays now.
  ex::ExecutorLink second(key);
  const std::uint32_t s2 = handshake(vehicle, second);
  EXPECT_GT(s2, s1);
  const Bytes d1 = encoded(command(s2, 1, 10), second.auth());
  EXPECT_EQ(vehicle.accept(d1.buf.data(), d1.size, out), ex::LinkVerdict::Accepted);
  const Bytes c3 = encoded(command(s1, 3, 3'000'000), first.auth());  // even one it never saw
  EXPECT_EQ(vehicle.accept(c3.buf.data(), c3.size, out), ex::LinkVerdict::Dropped);
  EXPECT_EQ(vehicle.accept(c1.buf.data(), c1.size, out), ex::LinkVerdict::Dropped);
  EXPECT_EQ(vehicle.counters().old_session, 2u);
  // Another vehicle start with the same key: nothing recorded before verifies there.
  ex::VehicleLink restarted(key);
  EXPECT_EQ(restarted.accept(d1.buf.data(), d1.size, out), ex::LinkVerdict::Dropped);
  EXPECT_EQ(restarted.last_status(), ex::DecodeStatus::BadTag);
}

TEST(LinkAuth, AReplayedOrForgedSessionStartDoesNotResetTheReceiver) {
  const ex::LinkKey key = ex::LinkKey::generate();
  ex::VehicleLink vehicle(key);
  ex::ExecutorLink executor(key);
  // The attacker recorded the Hello of this session.
  ex::Message hello;
  executor.hello(hello);
  hello.header = {ex::MessageType::Hello, 0, 1, 0};
  const Bytes recorded_hello = encoded(hello, executor.auth());
  ex::Message out;
  ASSERT_EQ(vehicle.accept(recorded_hello.buf.data(), recorded_hello.size, out), ex::LinkVerdict::Handshake);
  ex::PacketStamper stamper(0);
  Bytes welcome;
  welcome.size = vehicle.welcome(welcome.buf, stamper, 0);
  ASSERT_EQ(executor.accept(welcome.buf.data(), welcome.size, out), ex::LinkVerdict::Handshake);
  const std::uint32_t s = executor.session();
  const Bytes c5 = encoded(command(s, 5, 5'000'000), executor.auth());
  ASSERT_EQ(vehicle.accept(c5.buf.data(), c5.size, out), ex::LinkVerdict::Accepted);
  // The replayed Hello gets a Welcome for a session nobody can use without the key; a forged one
  // (wrong key) gets nothing. Neither resets the replay window: command 5 is still a duplicate.
  ASSERT_EQ(vehicle.accept(recorded_hello.buf.data(), recorded_hello.size, out), ex::LinkVerdict::Handshake);
  vehicle.welcome(welcome.buf, stamper, 0);
  const Bytes forged_hello = encoded(hello, ex::LinkAuth{ex::LinkKey::generate(), 0});
  EXPECT_EQ(vehicle.accept(forged_hello.buf.data(), forged_hello.size, out), ex::LinkVerdict::Dropped);
  EXPECT_EQ(vehicle.accept(c5.buf.data(), c5.size, out), ex::LinkVerdict::Dropped);
  EXPECT_EQ(vehicle.session(), s);
  // A forged packet claiming the new session (valid CRC, another key) does not start it either.
  const Bytes forged = encoded(command(s + 1, 1, 1), ex::LinkAuth{ex::LinkKey::generate(), 0});
  EXPECT_EQ(vehicle.accept(forged.buf.data(), forged.size, out), ex::LinkVerdict::Dropped);
  EXPECT_EQ(vehicle.session(), s);
  const Bytes c6 = encoded(command(s, 6, 6'000'000), executor.auth());
  EXPECT_EQ(vehicle.accept(c6.buf.data(), c6.size, out), ex::LinkVerdict::Accepted);
  // An old Welcome (another executor's nonce) does not establish a new executor.
  ex::ExecutorLink late(key);
  EXPECT_EQ(late.accept(welcome.buf.data(), welcome.size, out), ex::LinkVerdict::Dropped);
  EXPECT_FALSE(late.established());
}

TEST(LinkAuth, TheExecutorAcceptsOnlyItsSessionsTelemetry) {
  const ex::LinkKey key = ex::LinkKey::generate();
  ex::VehicleLink vehicle(key);
  ex::ExecutorLink executor(key);
  const std::uint32_t s = handshake(vehicle, executor);
  ex::Message t;
  t.header = {ex::MessageType::Telemetry, s, 1, 1000};
  ex::Message out;
  Bytes b = encoded(t, vehicle.auth());
  EXPECT_EQ(executor.accept(b.buf.data(), b.size, out), ex::LinkVerdict::Accepted);
  t.header = {ex::MessageType::Telemetry, s - 1, 2, 2000};  // another session's telemetry
  b = encoded(t, vehicle.auth());
  EXPECT_EQ(executor.accept(b.buf.data(), b.size, out), ex::LinkVerdict::Dropped);
  t.header = {ex::MessageType::Telemetry, s, 3, 3000};  // forged: another key
  b = encoded(t, ex::LinkAuth{ex::LinkKey::generate(), vehicle.auth().link_nonce});
  EXPECT_EQ(executor.accept(b.buf.data(), b.size, out), ex::LinkVerdict::Dropped);
  EXPECT_EQ(executor.counters().unauthenticated, 1u);
  EXPECT_EQ(executor.counters().old_session, 1u);
}

// The test: whoever can send to the vehicle's port but lacks the key cannot move it, and
// gets nothing back: forged Commands with a valid CRC and no or a wrong tag, forged session starts,
// and a genuine session's recorded packets replayed after it ended.
TEST(LinkAuth, ForgedAndReplayedCommandsLeaveTheMotorsStillAndGetNoAnswer) {
  const ex::LinkKey key = ex::LinkKey::generate();
  ex::SimulatorParams p;  // real time: an accepted Command would move the vehicle at once
  p.key = key;
  ex::SimulatorThread sim(prototype(), p);
  ex::UdpSocket attacker(ex::Endpoint{0x7F000001, 0});

  // A genuine executor's short session, recorded by the attacker; then the executor leaves and the
  // watchdog stops the vehicle.
  std::vector<Bytes> recorded;
  {
    ex::UdpSocket genuine(ex::Endpoint{0x7F000001, 0});
    ex::ExecutorLink link(key);
    ex::PacketStamper stamper(0);
    for (int tries = 0; tries < 50 && !link.established(); ++tries) {
      ex::Message hello;
      link.hello(hello);
      stamper.stamp(hello, ex::MessageType::Hello, ex::monotonic_ns());
      recorded.push_back(encoded(hello, link.auth()));
      genuine.send_to(sim.endpoint(), recorded.back().buf.data(), recorded.back().size);
      if (!genuine.wait_readable(50'000'000)) continue;
      ex::PacketBuffer buf;
      ex::Endpoint from;
      while (const std::size_t n = genuine.receive(buf, from)) {
        ex::Message m;
        link.authenticate(buf.data(), n, m);
      }
    }
    ASSERT_TRUE(link.established());
    stamper.set_session(link.session());
    for (int i = 0; i < 5; ++i) {
      ex::Message c = command(0, 0, 0, 0.0);  // zero references: the genuine session moves nothing
      stamper.stamp(c, ex::MessageType::Command, ex::monotonic_ns());
      recorded.push_back(encoded(c, link.auth()));
      genuine.send_to(sim.endpoint(), recorded.back().buf.data(), recorded.back().size);
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  const ex::SimulatorStats before = sim.stats();
  ASSERT_EQ(before.commands, 5u);
  const kin::Pose start = sim.true_pose();

  std::mt19937 rng(21);
  const ex::LinkAuth wrong{ex::LinkKey::generate(), 0};
  std::uint64_t forged = 0, replayed = 0;
  for (int round = 0; round < 300; ++round) {
    // Full-speed Commands with a valid CRC: no tag, a wrong key's tag, random tag bytes, and sessions
    // 1..3 (the current one, and the next ones a Hello would grant).
    for (std::uint32_t s = 1; s <= 3; ++s) {
      const ex::Message c = command(s, 1000 + static_cast<std::uint32_t>(round), ex::monotonic_ns(), 30);
      Bytes plain = encoded(c, ex::kInsecureAuth);
      attacker.send_to(sim.endpoint(), plain.buf.data(), plain.size);
      const Bytes keyed = encoded(c, wrong);
      attacker.send_to(sim.endpoint(), keyed.buf.data(), keyed.size);
      for (std::size_t i = plain.size - ex::kTagSize; i < plain.size; ++i) plain.buf[i] = static_cast<std::uint8_t>(rng());
      attacker.send_to(sim.endpoint(), plain.buf.data(), plain.size);
      forged += 3;
    }
    // The recorded session, Commands only (its Hellos would be answered: tested above).
    for (const Bytes& r : recorded) {
      if (r.buf[6] != static_cast<std::uint8_t>(ex::MessageType::Command)) continue;
      attacker.send_to(sim.endpoint(), r.buf.data(), r.size);
      ++replayed;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));  // within the socket's receive buffer
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  sim.stop();
  const ex::SimulatorStats after = sim.stats();
  EXPECT_EQ(after.commands, before.commands);  // not one acted on
  const kin::Pose end = sim.true_pose();
  // At rest but for the simulator's motor noise; one accepted full-speed Command would move it by cm.
  EXPECT_LT(std::hypot(end.x - start.x, end.y - start.y), 1e-3);
  EXPECT_LT(std::abs(end.theta - start.theta), 5e-3);
  EXPECT_EQ(after.received.unauthenticated - before.received.unauthenticated, forged);
  // Replayed from the attacker's address: not the session's (it would be a duplicate from the executor's).
  EXPECT_EQ(after.received.wrong_source - before.received.wrong_source, replayed);
  EXPECT_FALSE(attacker.wait_readable(0));  // nothing was sent back
}

TEST(LinkKeyFile, KeygenWritesMode0600AndRefusesToOverwrite) {
  const std::string dir = temp_dir("keygen");
  ASSERT_FALSE(dir.empty());
  const std::string path = dir + "/link.key";
  ex::write_new_key_file(path);
  struct stat st {};
  ASSERT_EQ(::stat(path.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
  const ex::LinkKey a = ex::load_key_file(path);
  EXPECT_TRUE(a.secure());
  EXPECT_THROW(ex::write_new_key_file(path), std::invalid_argument);
  EXPECT_EQ(ex::load_key_file(path).bytes(), a.bytes());  // untouched
  ex::write_new_key_file(dir + "/other.key");
  EXPECT_NE(ex::load_key_file(dir + "/other.key").bytes(), a.bytes());
}

TEST(LinkKeyFile, AKeyReadableByOthersOrMalformedIsRefusedNamingTheFile) {
  const std::string dir = temp_dir("perms");
  ASSERT_FALSE(dir.empty());
  const std::string path = dir + "/link.key";
  ex::write_new_key_file(path);
  auto error_of = [](const std::string& p) {
    try {
      ex::load_key_file(p);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  for (mode_t mode : {0640, 0604, 0660, 0620}) {
    ::chmod(path.c_str(), mode);
    const std::string why = error_of(path);
    EXPECT_NE(why.find(path), std::string::npos) << why;
    EXPECT_NE(why.find("too open"), std::string::npos) << why;
  }
  ::chmod(path.c_str(), 0400);
  EXPECT_EQ(error_of(path), "");
  const std::string bad = dir + "/bad.key";
  {
    std::ofstream(bad) << "not hex at all\n";
  }
  ::chmod(bad.c_str(), 0600);
  EXPECT_NE(error_of(bad).find("64 hex digits"), std::string::npos);
  EXPECT_NE(error_of(dir + "/missing.key").find("missing.key"), std::string::npos);
  EXPECT_NE(error_of(dir).find("not a regular file"), std::string::npos);
}
