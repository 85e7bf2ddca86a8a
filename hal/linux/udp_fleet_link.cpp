#include "hal/udp_fleet_link.hpp"

#include <array>
#include <cerrno>
#include <cstring>
#include <ctime>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/uio.h>
#include <unistd.h>

namespace usv::hal {

namespace {

constexpr std::int64_t kNsPerS = 1'000'000'000;

std::int64_t now_ns(clockid_t clock) {
  timespec ts{};
  clock_gettime(clock, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * kNsPerS + ts.tv_nsec;
}

/// Numeric IPv4 only (inet_pton never looks a name up); network byte order.
bool parse_ipv4(const std::string& text, std::uint32_t& address_be) {
  in_addr a{};
  if (inet_pton(AF_INET, text.c_str(), &a) != 1) return false;
  address_be = a.s_addr;
  return true;
}

bool is_multicast(std::uint32_t address_be) { return (ntohl(address_be) >> 28) == 0xEu; }

std::string endpoint_text(const std::string& address, std::uint16_t port) {
  return address + ":" + std::to_string(port);
}

std::string errno_text(int error_number) { return std::string(" (") + std::strerror(error_number) + ")"; }

sockaddr_in socket_address(std::uint32_t address_be, std::uint16_t port_be) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = address_be;
  a.sin_port = port_be;
  return a;
}

template <class T>
bool set_option(int fd, int level, int name, T value) {
  return ::setsockopt(fd, level, name, &value, sizeof value) == 0;
}

}  // namespace

UdpFleetLink::~UdpFleetLink() { close(); }

void UdpFleetLink::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  local_port_ = 0;
}

bool UdpFleetLink::fail(std::string& error, const std::string& reason) {
  close();
  peer_count_ = 0;
  error = reason;
  return false;
}

const UdpPeerCounters& UdpFleetLink::peer_counters(std::size_t index) const {
  if (index >= peer_count_) return zero_peer_counters_;
  return peer_counters_[index];
}

bool UdpFleetLink::open(const UdpLinkOptions& options, std::string& error) {
  close();
  peer_count_ = 0;
  peer_counters_ = {};
  multicast_ = !options.multicast_group.empty();

  std::uint32_t bind_be = 0;
  if (!parse_ipv4(options.bind_address, bind_be)) {
    return fail(error, "bad bind address '" + options.bind_address +
                           "' (a numeric IPv4 address expected, e.g. 0.0.0.0 or 127.0.0.1)");
  }
  std::uint32_t group_be = 0;
  std::uint32_t interface_be = 0;
  if (multicast_) {
    if (!parse_ipv4(options.multicast_group, group_be) || !is_multicast(group_be)) {
      return fail(error, "bad multicast group '" + options.multicast_group +
                             "' (an IPv4 multicast address, 224.0.0.0 to 239.255.255.255, expected)");
    }
    if (options.multicast_port == 0) {
      return fail(error, "multicast group " + options.multicast_group + " needs a port (multicast_port 0)");
    }
    if (!options.peers.empty()) {
      return fail(error, "both peers and multicast group " + options.multicast_group + " given: one or the other");
    }
    if (!parse_ipv4(options.multicast_interface, interface_be)) {
      return fail(error, "bad multicast interface address '" + options.multicast_interface +
                             "' (a numeric IPv4 address of a local interface expected)");
    }
    if (options.ttl < 0 || options.ttl > 255) {
      return fail(error, "bad multicast ttl " + std::to_string(options.ttl) + " (0..255)");
    }
  }
  if (options.peers.size() > kMaxPeers) {
    return fail(error, std::to_string(options.peers.size()) + " peers, at most " + std::to_string(kMaxPeers));
  }

  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) return fail(error, "cannot open a UDP socket" + errno_text(errno));
  fd_ = fd;
  // Receive stamps (wall clock, shifted to CLOCK_MONOTONIC in receive()); without them the time
  // of the read is used, so a refusal is not fatal.
  set_option(fd, SOL_SOCKET, SO_TIMESTAMPNS, 1);

  const std::uint16_t port = multicast_ ? options.multicast_port : options.port;
  const std::string where = endpoint_text(options.bind_address, port);
  if (multicast_ && !set_option(fd, SOL_SOCKET, SO_REUSEADDR, 1)) {
    return fail(error, "cannot share UDP port " + std::to_string(port) + errno_text(errno));
  }
  const sockaddr_in local = socket_address(bind_be, htons(port));
  // NOLINTNEXTLINE(cppcoreguidelines-pro-type-reinterpret-cast): bind() takes the generic sockaddr
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&local), sizeof local) != 0) {
    return fail(error, "cannot bind UDP " + where + errno_text(errno));
  }
  sockaddr_in bound{};
  socklen_t bound_length = sizeof bound;
  // NOLINTNEXTLINE(cppcoreguidelines-pro-type-reinterpret-cast): as bind()
  if (::getsockname(fd, reinterpret_cast<sockaddr*>(&bound), &bound_length) != 0) {
    return fail(error, "cannot read the bound address of UDP " + where + errno_text(errno));
  }
  local_port_ = ntohs(bound.sin_port);

  if (multicast_) {
    const std::string group = options.multicast_group + " on " + options.multicast_interface;
    in_addr interface_address{};
    interface_address.s_addr = interface_be;
    ip_mreq join{};
    join.imr_multiaddr.s_addr = group_be;
    join.imr_interface.s_addr = interface_be;
    if (!set_option(fd, IPPROTO_IP, IP_MULTICAST_IF, interface_address)) {
      return fail(error, "cannot send to multicast group " + group + errno_text(errno));
    }
    if (!set_option(fd, IPPROTO_IP, IP_MULTICAST_TTL, options.ttl) ||
        !set_option(fd, IPPROTO_IP, IP_MULTICAST_LOOP, options.loopback ? 1 : 0)) {
      return fail(error, "cannot set multicast ttl / loop for " + group + errno_text(errno));
    }
    // Only the groups this socket joined, not every group some socket of the host joined.
    set_option(fd, IPPROTO_IP, IP_MULTICAST_ALL, 0);
    if (!set_option(fd, IPPROTO_IP, IP_ADD_MEMBERSHIP, join)) {
      return fail(error, "cannot join multicast group " + group + errno_text(errno));
    }
    peers_[0] = {group_be, htons(options.multicast_port)};
    peer_count_ = 1;
    return true;
  }
  for (const auto& [address, peer_port] : options.peers) {
    if (!add_peer(address, peer_port, error)) {
      close();
      peer_count_ = 0;
      return false;
    }
  }
  return true;
}

bool UdpFleetLink::add_peer(const std::string& address, std::uint16_t port, std::string& error) {
  if (multicast_) {
    error = "peer " + endpoint_text(address, port) + " refused: a multicast link sends to its group only";
    return false;
  }
  if (peer_count_ == kMaxPeers) {
    error = "peer " + endpoint_text(address, port) + " refused: at most " + std::to_string(kMaxPeers) + " peers";
    return false;
  }
  std::uint32_t address_be = 0;
  if (!parse_ipv4(address, address_be) || address_be == 0) {
    error = "bad peer address '" + address + "' (a numeric IPv4 address expected, e.g. 127.0.0.1)";
    return false;
  }
  if (port == 0) {
    error = "peer " + address + " has port 0";
    return false;
  }
  peers_[peer_count_] = {address_be, htons(port)};
  peer_counters_[peer_count_] = {};
  ++peer_count_;
  return true;
}

LinkStatus UdpFleetLink::send(const std::uint8_t* data, std::size_t length) {
  if (fd_ < 0) return LinkStatus::kDown;
  if (length > kMaxDatagramBytes) {
    ++counters_.too_long;
    return LinkStatus::kTooLong;
  }
  if (data == nullptr && length > 0) return LinkStatus::kError;
  if (peer_count_ == 0) return LinkStatus::kDown;
  LinkStatus result = LinkStatus::kOk;
  for (std::size_t i = 0; i < peer_count_; ++i) {
    const sockaddr_in to = socket_address(peers_[i].address_be, peers_[i].port_be);
    // NOLINTNEXTLINE(cppcoreguidelines-pro-type-reinterpret-cast): sendto() takes the generic sockaddr
    const auto* to_address = reinterpret_cast<const sockaddr*>(&to);
    const ssize_t n = ::sendto(fd_, data, length, MSG_DONTWAIT | MSG_NOSIGNAL, to_address, sizeof to);
    LinkStatus status = LinkStatus::kOk;
    if (n == static_cast<ssize_t>(length)) {
      ++counters_.sent;
      ++peer_counters_[i].sent;
    } else if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == ENOBUFS)) {
      ++counters_.tx_busy;
      ++peer_counters_[i].tx_busy;
      status = LinkStatus::kBusy;
    } else {
      ++counters_.tx_errors;
      ++peer_counters_[i].tx_errors;
      const bool unreachable = n < 0 && (errno == ENETUNREACH || errno == EHOSTUNREACH || errno == ENETDOWN);
      status = unreachable ? LinkStatus::kDown : LinkStatus::kError;
    }
    if (result == LinkStatus::kOk) result = status;
  }
  return result;
}

LinkStatus UdpFleetLink::receive(ReceivedDatagram& out) {
  if (fd_ < 0) return LinkStatus::kDown;
  for (int attempt = 0; attempt < kMaxSkippedPerReceive; ++attempt) {
    std::array<std::uint8_t, kMaxDatagramBytes> buffer{};  // `out` is written only on kOk
    iovec iov{buffer.data(), buffer.size()};
    alignas(cmsghdr) std::array<char, CMSG_SPACE(sizeof(timespec))> control{};
    msghdr msg{};
    msg.msg_iov = &iov;
    msg.msg_iovlen = 1;
    msg.msg_control = control.data();
    msg.msg_controllen = control.size();
    // MSG_TRUNC: the return value is the datagram's real length, even when it did not fit.
    const ssize_t n = ::recvmsg(fd_, &msg, MSG_DONTWAIT | MSG_TRUNC);
    if (n < 0) {
      if (errno == EAGAIN || errno == EWOULDBLOCK) return LinkStatus::kEmpty;
      ++counters_.rx_errors;
      return LinkStatus::kError;
    }
    if (static_cast<std::size_t>(n) > kMaxDatagramBytes || (msg.msg_flags & MSG_TRUNC) != 0) {
      ++counters_.truncated;
      continue;
    }
    std::int64_t stamp_ns = now_ns(CLOCK_MONOTONIC);
    for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
      if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_TIMESTAMPNS) {
        timespec ts{};
        std::memcpy(&ts, CMSG_DATA(c), sizeof ts);
        // The stamp is wall-clock; the loop runs on CLOCK_MONOTONIC, so shift by its age now.
        const std::int64_t age_ns =
            now_ns(CLOCK_REALTIME) - (static_cast<std::int64_t>(ts.tv_sec) * kNsPerS + ts.tv_nsec);
        if (age_ns >= 0 && age_ns < kNsPerS) stamp_ns -= age_ns;
      }
    }
    const auto length = static_cast<std::size_t>(n);
    std::memcpy(out.data.data(), buffer.data(), length);
    out.length = length;
    out.receive_time_ns = stamp_ns;
    ++counters_.received;
    return LinkStatus::kOk;
  }
  return LinkStatus::kEmpty;
}

}  // namespace usv::hal
