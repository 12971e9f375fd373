// The UDP transport over loopback, and link URL parsing.
#include "holoplan/executor/udp_link.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace ex = holoplan::executor;

TEST(UdpLink, ParsesLinkUrlsAndRejectsBadOnes) {
  const ex::Endpoint e = ex::parse_link_url("udp://127.0.0.1:47600");
  EXPECT_EQ(e.address, 0x7F000001u);
  EXPECT_EQ(e.port, 47600);
  EXPECT_EQ(e.to_string(), "127.0.0.1:47600");
  EXPECT_EQ(ex::parse_endpoint("localhost:9").port, 9);
  EXPECT_THROW(ex::parse_link_url("tcp://127.0.0.1:1"), std::invalid_argument);
  EXPECT_THROW(ex::parse_link_url("udp://127.0.0.1"), std::invalid_argument);
  EXPECT_THROW(ex::parse_link_url("udp://127.0.0.1:70000"), std::invalid_argument);
  EXPECT_THROW(ex::parse_link_url("udp://host.example:5"), std::invalid_argument);
  EXPECT_THROW(ex::parse_link_url("udp://127.0.0.1:5x"), std::invalid_argument);
}

TEST(UdpLink, SendsAndReceivesMessagesOverLoopback) {
  ex::UdpSocket a(ex::Endpoint{0x7F000001, 0});
  ex::UdpSocket b(ex::Endpoint{0x7F000001, 0});
  ASSERT_NE(b.local().port, 0);
  ex::PacketBuffer buf;
  ex::Endpoint from;
  EXPECT_EQ(b.receive(buf, from), 0u);  // non-blocking: nothing waiting
  ex::Message m;
  m.header = {ex::MessageType::Command, 3, 1, 10};
  m.command.motor_velocity[2] = 4.5;
  ASSERT_TRUE(a.send_message(b.local(), m));
  ASSERT_TRUE(b.wait_readable(1'000'000'000));
  const std::size_t n = b.receive(buf, from);
  ASSERT_EQ(n, ex::kHeaderSize + 32 + ex::kTagSize);
  EXPECT_EQ(from.port, a.local().port);
  ex::Message out;
  ASSERT_EQ(ex::decode(buf.data(), n, out), ex::DecodeStatus::Ok);
  EXPECT_EQ(out.command.motor_velocity[2], 4.5);
}

TEST(UdpLink, BindingATakenPortFailsWithAMessage) {
  ex::UdpSocket a(ex::Endpoint{0x7F000001, 0});
  try {
    ex::UdpSocket b(a.local());
    FAIL() << "second bind succeeded";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(a.local().to_string()), std::string::npos);
  }
}
