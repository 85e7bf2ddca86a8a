#include "hal/socketcan_bus.hpp"

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>
#include <ctime>

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <sys/uio.h>
#include <unistd.h>

namespace usv::hal {

namespace {

std::int64_t monotonic_now_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

/// Identifier bits that carry the PGN: data page, PF, and PS only when PF >= 240 (PDU2).
void pgn_filter(std::uint32_t pgn, can_filter& f) {
  const std::uint32_t pf = (pgn >> 8) & 0xFFu;
  const std::uint32_t pgn_bits = pf >= 240 ? 0x3FFFFu : 0x3FF00u;
  f.can_id = ((pgn & pgn_bits) << 8) | CAN_EFF_FLAG;
  f.can_mask = (pgn_bits << 8) | CAN_EFF_FLAG | CAN_RTR_FLAG;
}

}  // namespace

SocketCanBus::~SocketCanBus() { close_socket(); }

void SocketCanBus::close_socket() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

bool SocketCanBus::open(const std::string& interface_name, const SocketCanOptions& options, std::string& error) {
  if (interface_name.empty() || interface_name.size() >= IFNAMSIZ) {
    error = "invalid CAN interface name '" + interface_name + "'";
    return false;
  }
  name_.fill('\0');
  std::memcpy(name_.data(), interface_name.data(), interface_name.size());
  options_ = options;
  return open_socket(&error);
}

bool SocketCanBus::open_socket(std::string* error) {
  close_socket();
  const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) {
    if (error != nullptr) *error = std::string("cannot open a CAN socket (") + std::strerror(errno) + "): does this kernel have CAN support?";
    return false;
  }
  const unsigned index = if_nametoindex(name_.data());
  if (index == 0) {
    if (error != nullptr) *error = std::string("no such CAN interface '") + name_.data() + "'";
    ::close(fd);
    return false;
  }
  ifreq ifr{};
  std::memcpy(ifr.ifr_name, name_.data(), sizeof ifr.ifr_name < name_.size() ? sizeof ifr.ifr_name : name_.size());
  if (::ioctl(fd, SIOCGIFFLAGS, &ifr) == 0 && (ifr.ifr_flags & IFF_UP) == 0) {
    if (error != nullptr) *error = std::string("CAN interface '") + name_.data() + "' is down";
    ::close(fd);
    return false;
  }
  if (options_.pgn_count > 0) {
    std::array<can_filter, 16> filters{};  // as many as SocketCanOptions::pgns
    const std::size_t n = std::min(static_cast<std::size_t>(options_.pgn_count), filters.size());
    for (std::size_t i = 0; i < n; ++i) pgn_filter(options_.pgns[i], filters[i]);
    ::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, filters.data(), static_cast<socklen_t>(n * sizeof(can_filter)));
  }
  const can_err_mask_t err_mask = CAN_ERR_MASK;
  ::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof err_mask);
  if (options_.receive_timestamps) {
    const int on = 1;
    ::setsockopt(fd, SOL_SOCKET, SO_TIMESTAMP, &on, sizeof on);
  }
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(index);
  // NOLINTNEXTLINE(cppcoreguidelines-pro-type-reinterpret-cast): bind() takes the generic sockaddr; sockaddr_can is its CAN form
  if (::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    if (error != nullptr) *error = std::string("cannot bind to CAN interface '") + name_.data() + "' (" + std::strerror(errno) + ")";
    ::close(fd);
    return false;
  }
  fd_ = fd;
  return true;
}

bool SocketCanBus::try_reopen() {
  ++counters_.reopen_attempts;
  return open_socket(nullptr);
}

CanStatus SocketCanBus::send(const CanFrame& frame) {
  if (fd_ < 0) return CanStatus::kDown;
  can_frame f{};
  f.can_id = (frame.id & CAN_EFF_MASK) | CAN_EFF_FLAG;
  f.can_dlc = frame.length > 8 ? 8 : frame.length;
  std::memcpy(f.data, frame.data.data(), f.can_dlc);
  const ssize_t n = ::write(fd_, &f, sizeof f);
  if (n == static_cast<ssize_t>(sizeof f)) {
    ++counters_.sent;
    return CanStatus::kOk;
  }
  if (n < 0 && (errno == ENOBUFS || errno == EAGAIN)) {
    ++counters_.tx_busy;
    return CanStatus::kBusy;
  }
  ++counters_.tx_errors;
  if (n < 0 && (errno == ENETDOWN || errno == ENODEV || errno == ENXIO)) {
    close_socket();
    return CanStatus::kDown;
  }
  return CanStatus::kError;
}

void SocketCanBus::count_error_frame(std::uint32_t can_id, const std::uint8_t* data) {
  CanErrorCounters& e = counters_.errors;
  if ((can_id & CAN_ERR_BUSOFF) != 0) ++e.bus_off;
  if ((can_id & CAN_ERR_LOSTARB) != 0) ++e.lost_arbitration;
  if ((can_id & CAN_ERR_CRTL) != 0) {
    if ((data[1] & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) != 0) ++e.error_passive;
    else if ((data[1] & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)) != 0) ++e.error_warning;
    else ++e.controller;
  }
  if ((can_id & CAN_ERR_PROT) != 0) ++e.protocol;
  if ((can_id & CAN_ERR_TRX) != 0) ++e.transceiver;
  if ((can_id & CAN_ERR_ACK) != 0) ++e.no_ack;
  if ((can_id & CAN_ERR_BUSERROR) != 0) ++e.bus_error;
  if ((can_id & CAN_ERR_RESTARTED) != 0) ++e.restarted;
  if ((can_id & (CAN_ERR_BUSOFF | CAN_ERR_LOSTARB | CAN_ERR_CRTL | CAN_ERR_PROT | CAN_ERR_TRX | CAN_ERR_ACK |
                 CAN_ERR_BUSERROR | CAN_ERR_RESTARTED)) == 0) {
    ++e.other;
  }
}

CanStatus SocketCanBus::receive(ReceivedFrame& out) {
  if (fd_ < 0) return CanStatus::kDown;
  // Bounded: error and standard frames are consumed here, at most this many per call.
  for (int attempt = 0; attempt < 16; ++attempt) {
    can_frame f{};
    iovec iov{&f, sizeof f};
    alignas(cmsghdr) std::array<char, CMSG_SPACE(sizeof(timeval))> control{};
    msghdr msg{};
    msg.msg_iov = &iov;
    msg.msg_iovlen = 1;
    msg.msg_control = control.data();
    msg.msg_controllen = control.size();
    const ssize_t n = ::recvmsg(fd_, &msg, MSG_DONTWAIT);
    if (n < 0) {
      if (errno == EAGAIN || errno == EWOULDBLOCK) return CanStatus::kEmpty;
      ++counters_.rx_errors;
      if (errno == ENETDOWN || errno == ENODEV || errno == ENXIO) {
        close_socket();
        return CanStatus::kDown;
      }
      return CanStatus::kError;
    }
    if (n != static_cast<ssize_t>(sizeof f)) {
      ++counters_.rx_errors;
      continue;
    }
    if ((f.can_id & CAN_ERR_FLAG) != 0) {
      count_error_frame(f.can_id, f.data);
      continue;
    }
    if ((f.can_id & CAN_EFF_FLAG) == 0 || (f.can_id & CAN_RTR_FLAG) != 0) {
      ++counters_.standard_frames;
      continue;
    }
    out.frame.id = f.can_id & CAN_EFF_MASK;
    out.frame.length = f.can_dlc > 8 ? 8 : f.can_dlc;
    std::memcpy(out.frame.data.data(), f.data, out.frame.length);
    // SO_TIMESTAMP is wall-clock; the loop runs on CLOCK_MONOTONIC, so shift it by the offset now.
    out.receive_time_ns = monotonic_now_ns();
    for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
      if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_TIMESTAMP) {
        timeval tv{};
        std::memcpy(&tv, CMSG_DATA(c), sizeof tv);
        timespec real{};
        clock_gettime(CLOCK_REALTIME, &real);
        const std::int64_t real_ns = static_cast<std::int64_t>(real.tv_sec) * 1000000000 + real.tv_nsec;
        const std::int64_t stamp_ns = static_cast<std::int64_t>(tv.tv_sec) * 1000000000 + tv.tv_usec * 1000;
        const std::int64_t age_ns = real_ns - stamp_ns;
        if (age_ns >= 0 && age_ns < 1000000000) out.receive_time_ns -= age_ns;
      }
    }
    ++counters_.received;
    return CanStatus::kOk;
  }
  return CanStatus::kEmpty;
}

}  // namespace usv::hal
