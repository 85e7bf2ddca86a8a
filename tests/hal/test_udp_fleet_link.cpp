// UdpFleetLink on the loopback interface only (127.0.0.1, ephemeral ports; multicast on lo with
// TTL 0): datagrams exchanged, non-blocking receive, oversize in both directions, several peers,
// one-line start-up errors, and no heap in send and receive.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include "alloc_counter.hpp"
#include "hal/monotonic_clock.hpp"
#include "hal/udp_fleet_link.hpp"
#include "link_test_support.hpp"

namespace usv::hal::udp_fleet_link_test {
namespace {

using test::number_of;
using test::numbered_datagram;
using test::send_numbered;

constexpr const char* kLoopback = "127.0.0.1";
constexpr std::int64_t kMs = 1'000'000;

// A link on 127.0.0.1 with an ephemeral port and no peers yet.
std::unique_ptr<UdpFleetLink> loopback_link() {
  auto link = std::make_unique<UdpFleetLink>();
  UdpLinkOptions options;
  options.bind_address = kLoopback;
  std::string error;
  EXPECT_TRUE(link->open(options, error)) << error;
  EXPECT_NE(link->local_port(), 0);
  return link;
}

// Loopback delivery is practically immediate; wait at most a second for it, politely.
LinkStatus receive_within_1s(UdpFleetLink& link, ReceivedDatagram& out) {
  MonotonicClock clock;
  LinkStatus status = LinkStatus::kEmpty;
  for (int i = 0; i < 1000; ++i) {
    status = link.receive(out);
    if (status != LinkStatus::kEmpty) return status;
    clock.sleep_until_ns(clock.now_ns() + kMs);
  }
  return status;
}

void expect_one_line_error(const UdpLinkOptions& options, const std::string& wanted) {
  UdpFleetLink link;
  std::string error;
  EXPECT_FALSE(link.open(options, error)) << wanted;
  EXPECT_FALSE(link.is_open());
  EXPECT_NE(error.find(wanted), std::string::npos) << "wanted '" << wanted << "', got: " << error;
  EXPECT_EQ(error.find('\n'), std::string::npos) << error;
  EXPECT_EQ(link.send(reinterpret_cast<const std::uint8_t*>("x"), 1), LinkStatus::kDown);
}

TEST(UdpFleetLink, TwoLinksOnLoopbackExchangeDatagrams) {
  auto a = loopback_link();
  auto b = loopback_link();
  ASSERT_NE(a->local_port(), b->local_port());
  std::string error;
  ASSERT_TRUE(a->add_peer(kLoopback, b->local_port(), error)) << error;
  ASSERT_TRUE(b->add_peer(kLoopback, a->local_port(), error)) << error;
  MonotonicClock clock;
  for (std::uint32_t n = 0; n < 20; ++n) {
    FleetLink& from = n % 2 == 0 ? static_cast<FleetLink&>(*a) : *b;
    UdpFleetLink& to = n % 2 == 0 ? *b : *a;
    const std::int64_t before_ns = clock.now_ns();
    ASSERT_EQ(send_numbered(from, n, 211), LinkStatus::kOk);
    ReceivedDatagram d;
    ASSERT_EQ(receive_within_1s(to, d), LinkStatus::kOk) << n;
    const std::int64_t after_ns = clock.now_ns();
    ASSERT_EQ(d.length, 211U);
    EXPECT_EQ(number_of(d), n);
    const test::NumberedDatagram sent = numbered_datagram(n, 211);
    EXPECT_TRUE(std::equal(d.data.begin(), d.data.begin() + 211, sent.data.begin()));
    // Stamped on CLOCK_MONOTONIC between the send and the end of the read (1 ms of slack for
    // the shift from the wall-clock stamp).
    EXPECT_GE(d.receive_time_ns, before_ns - kMs);
    EXPECT_LE(d.receive_time_ns, after_ns + kMs);
  }
  EXPECT_EQ(a->counters().sent, 10U);
  EXPECT_EQ(a->counters().received, 10U);
  EXPECT_EQ(b->counters().sent, 10U);
  EXPECT_EQ(b->counters().received, 10U);
  EXPECT_EQ(a->counters().tx_errors + b->counters().tx_errors, 0U);
}

TEST(UdpFleetLink, ReceiveTimeIsTheArrivalNotTheRead) {
  auto a = loopback_link();
  auto b = loopback_link();
  std::string error;
  ASSERT_TRUE(a->add_peer(kLoopback, b->local_port(), error)) << error;
  MonotonicClock clock;
  const std::int64_t sent_ns = clock.now_ns();
  ASSERT_EQ(send_numbered(*a, 1), LinkStatus::kOk);
  clock.sleep_until_ns(sent_ns + 30 * kMs);  // read late: the kernel's stamp still says when
  const std::int64_t read_ns = clock.now_ns();
  ReceivedDatagram d;
  ASSERT_EQ(b->receive(d), LinkStatus::kOk);
  EXPECT_GE(d.receive_time_ns, sent_ns - kMs);
  EXPECT_LT(d.receive_time_ns, read_ns - 20 * kMs);
}

TEST(UdpFleetLink, ReceiveWithNothingPendingReturnsEmptyAtOnce) {
  auto link = loopback_link();
  MonotonicClock clock;
  const std::int64_t start_ns = clock.now_ns();
  ReceivedDatagram d;
  d.length = 99;
  for (int i = 0; i < 100; ++i) EXPECT_EQ(link->receive(d), LinkStatus::kEmpty);
  EXPECT_LT(clock.now_ns() - start_ns, 100 * kMs);  // 100 calls, none of them waited
  EXPECT_EQ(d.length, 99U);                          // untouched
  EXPECT_EQ(link->counters().rx_errors, 0U);
}

TEST(UdpFleetLink, OversizeSendIsTooLongAndTheLimitItselfPasses) {
  auto a = loopback_link();
  auto b = loopback_link();
  std::string error;
  ASSERT_TRUE(a->add_peer(kLoopback, b->local_port(), error)) << error;
  const test::NumberedDatagram big = numbered_datagram(5, kMaxDatagramBytes);
  EXPECT_EQ(a->send(big.data.data(), kMaxDatagramBytes + 1), LinkStatus::kTooLong);
  EXPECT_EQ(a->counters().too_long, 1U);
  EXPECT_EQ(a->counters().sent, 0U);
  EXPECT_EQ(a->send(nullptr, 4), LinkStatus::kError);
  ASSERT_EQ(a->send(big.data.data(), kMaxDatagramBytes), LinkStatus::kOk);
  ASSERT_EQ(a->send(nullptr, 0), LinkStatus::kOk);  // an empty datagram is a datagram
  ReceivedDatagram d;
  ASSERT_EQ(receive_within_1s(*b, d), LinkStatus::kOk);
  EXPECT_EQ(d.length, kMaxDatagramBytes);
  EXPECT_EQ(number_of(d), 5U);
  ASSERT_EQ(receive_within_1s(*b, d), LinkStatus::kOk);
  EXPECT_EQ(d.length, 0U);
  EXPECT_EQ(b->receive(d), LinkStatus::kEmpty);
}

TEST(UdpFleetLink, OversizeReceivedDatagramIsCountedTruncatedAndDropped) {
  auto b = loopback_link();
  // A plain socket of the test sends what no FleetLink would: 600 bytes, then 10.
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  ASSERT_GE(fd, 0);
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(b->local_port());
  ASSERT_EQ(inet_pton(AF_INET, kLoopback, &to.sin_addr), 1);
  std::array<std::uint8_t, 600> big{};
  big.fill(0xAB);
  const auto* addr = reinterpret_cast<const sockaddr*>(&to);
  ASSERT_EQ(::sendto(fd, big.data(), big.size(), 0, addr, sizeof to), 600);
  ASSERT_EQ(::sendto(fd, big.data(), 513, 0, addr, sizeof to), 513);
  ASSERT_EQ(::sendto(fd, big.data(), 10, 0, addr, sizeof to), 10);
  ::close(fd);
  ReceivedDatagram d;
  ASSERT_EQ(receive_within_1s(*b, d), LinkStatus::kOk);
  EXPECT_EQ(d.length, 10U);  // the two oversize ones were skipped
  EXPECT_EQ(b->counters().truncated, 2U);
  EXPECT_EQ(b->counters().received, 1U);
  EXPECT_EQ(b->receive(d), LinkStatus::kEmpty);
}

TEST(UdpFleetLink, UnicastGoesToEveryPeerAndCountsPerPeer) {
  auto b = loopback_link();
  auto c = loopback_link();
  UdpFleetLink a;
  UdpLinkOptions options;
  options.bind_address = kLoopback;
  options.peers = {{kLoopback, b->local_port()}, {kLoopback, c->local_port()}};
  std::string error;
  ASSERT_TRUE(a.open(options, error)) << error;
  EXPECT_EQ(a.peer_count(), 2U);
  for (std::uint32_t n = 0; n < 3; ++n) ASSERT_EQ(send_numbered(a, n), LinkStatus::kOk);
  for (UdpFleetLink* to : {b.get(), c.get()}) {
    for (std::uint32_t n = 0; n < 3; ++n) {
      ReceivedDatagram d;
      ASSERT_EQ(receive_within_1s(*to, d), LinkStatus::kOk);
      EXPECT_EQ(number_of(d), n);
    }
  }
  EXPECT_EQ(a.counters().sent, 6U);  // three datagrams, two peers
  EXPECT_EQ(a.peer_counters(0).sent, 3U);
  EXPECT_EQ(a.peer_counters(1).sent, 3U);
  EXPECT_EQ(a.peer_counters(2).sent, 0U);  // out of range: zeros
}

TEST(UdpFleetLink, WithoutDestinationOrSocketSendIsDown) {
  auto a = loopback_link();
  EXPECT_EQ(send_numbered(*a, 1), LinkStatus::kDown);  // open, but no peer yet
  a->close();
  EXPECT_FALSE(a->is_open());
  EXPECT_EQ(a->local_port(), 0);
  EXPECT_EQ(send_numbered(*a, 1), LinkStatus::kDown);
  ReceivedDatagram d;
  EXPECT_EQ(a->receive(d), LinkStatus::kDown);
  UdpFleetLink never_opened;
  EXPECT_EQ(never_opened.receive(d), LinkStatus::kDown);
}

TEST(UdpFleetLink, BadOptionsGiveOneLineErrors) {
  UdpLinkOptions o;
  o.bind_address = "300.1.1.1";
  expect_one_line_error(o, "bad bind address '300.1.1.1'");
  o.bind_address = "localhost";  // numeric only: no name lookup at start-up
  expect_one_line_error(o, "bad bind address 'localhost'");
  o.bind_address = kLoopback;
  o.peers = {{"127.0.0.x", 5000}};
  expect_one_line_error(o, "bad peer address '127.0.0.x'");
  o.peers = {{kLoopback, 0}};
  expect_one_line_error(o, "peer 127.0.0.1 has port 0");
  o.peers.assign(UdpFleetLink::kMaxPeers + 1, {kLoopback, 5000});
  expect_one_line_error(o, "17 peers, at most 16");
  o.peers.clear();
  o.multicast_group = "10.1.2.3";
  o.multicast_port = 5000;
  expect_one_line_error(o, "bad multicast group '10.1.2.3'");
  o.multicast_group = "239.255.0.1";
  o.multicast_port = 0;
  expect_one_line_error(o, "needs a port");
  o.multicast_port = 5000;
  o.peers = {{kLoopback, 5000}};
  expect_one_line_error(o, "both peers and multicast group");
  o.peers.clear();
  o.ttl = 256;
  expect_one_line_error(o, "bad multicast ttl 256");
  o.ttl = 0;
  o.multicast_interface = "lo";
  expect_one_line_error(o, "bad multicast interface address 'lo'");

  // A port already bound by another link.
  auto first = loopback_link();
  UdpLinkOptions taken;
  taken.bind_address = kLoopback;
  taken.port = first->local_port();
  expect_one_line_error(taken, "cannot bind UDP 127.0.0.1:" + std::to_string(first->local_port()));

  UdpFleetLink link;
  UdpLinkOptions plain;
  plain.bind_address = kLoopback;
  std::string error;
  ASSERT_TRUE(link.open(plain, error)) << error;
  EXPECT_FALSE(link.add_peer("0.0.0.0", 5000, error));
  EXPECT_NE(error.find("bad peer address '0.0.0.0'"), std::string::npos) << error;
  for (std::size_t i = 0; i < UdpFleetLink::kMaxPeers; ++i) ASSERT_TRUE(link.add_peer(kLoopback, 5000, error));
  EXPECT_FALSE(link.add_peer(kLoopback, 5000, error));
  EXPECT_NE(error.find("at most 16 peers"), std::string::npos) << error;
}

TEST(UdpFleetLink, MulticastOnTheLoopbackInterface) {
  // A free port for the group: the kernel's ephemeral choice, released at once.
  std::uint16_t port = 0;
  {
    auto probe = loopback_link();
    port = probe->local_port();
  }
  UdpLinkOptions o;
  o.multicast_group = "239.255.18.1";
  o.bind_address = o.multicast_group;  // only the group's datagrams
  o.multicast_port = port;
  o.multicast_interface = kLoopback;   // lo only, and TTL 0: never off this host
  o.ttl = 0;
  o.loopback = true;
  UdpFleetLink a, b;
  std::string error;
  if (!a.open(o, error)) GTEST_SKIP() << "this kernel refuses multicast on the loopback interface: " << error;
  ASSERT_TRUE(b.open(o, error)) << error;
  EXPECT_EQ(a.local_port(), port);
  EXPECT_EQ(a.peer_count(), 1U);
  EXPECT_FALSE(a.add_peer(kLoopback, 5000, error));
  EXPECT_NE(error.find("multicast link"), std::string::npos) << error;
  ASSERT_EQ(send_numbered(a, 42, 100), LinkStatus::kOk);
  ReceivedDatagram d;
  ASSERT_EQ(receive_within_1s(b, d), LinkStatus::kOk);
  EXPECT_EQ(number_of(d), 42U);
  EXPECT_EQ(d.length, 100U);
  // With the loop on, every member of the host gets a copy, the sender too (docs/link.md).
  ASSERT_EQ(receive_within_1s(a, d), LinkStatus::kOk);
  EXPECT_EQ(number_of(d), 42U);
  EXPECT_EQ(a.counters().sent, 1U);
}

TEST(UdpFleetLinkAlloc, SendAndReceiveDoNotAllocate) {
  auto a = loopback_link();
  auto b = loopback_link();
  std::string error;
  ASSERT_TRUE(a->add_peer(kLoopback, b->local_port(), error)) << error;
  const test::NumberedDatagram payload = numbered_datagram(9, 211);
  ReceivedDatagram d;
  usv::test::AllocationCounter counter;
  std::uint64_t received = 0;
  for (int n = 0; n < 2'000; ++n) {
    a->send(payload.data.data(), payload.length);
    while (b->receive(d) == LinkStatus::kOk) ++received;
  }
  a->send(payload.data.data(), kMaxDatagramBytes + 1);
  b->receive(d);
  EXPECT_EQ(counter.allocations(), 0U);
  EXPECT_EQ(counter.deallocations(), 0U);
  EXPECT_GT(received, 1'000U);  // loopback keeps up; most arrive before the next read
}

}  // namespace
}  // namespace usv::hal::udp_fleet_link_test
