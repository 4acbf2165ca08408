// SPDX-License-Identifier: Apache-2.0
// socketcan_port.cpp - the CanPort on a raw CAN FD socket (socketcan_port.hpp): opening and filtering it, sends,
// receives with kernel timestamps, error frames mapped to the bus state, and the receive ring.
#include "ntoa/hal/socketcan_port.hpp"

#include <fcntl.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if_arp.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <vector>

#include "ntoa/enum_names.hpp"
#include "ntoa/hal/posix_clock.hpp"

namespace ntoa::hal {

constexpr std::array<const char*, 6> kOpenStatusNames{
    {"ok", "no_kernel_can_support", "no_such_interface", "interface_down", "not_can", "failed"}};
const char* to_string(OpenStatus s) { return enum_name(s, kOpenStatusNames); }

SocketCanPort::~SocketCanPort() {
  if (fd_ >= 0) ::close(fd_);
}

namespace {

OpenStatus fail(OpenStatus s, std::string& error, const std::string& what, int fd) {
  error = what;
  if (fd >= 0) ::close(fd);
  return s;
}

std::string errno_text() { return std::strerror(errno); }

}  // namespace

OpenStatus SocketCanPort::open(const std::string& interface, const CanFilterSpec* filters, int filter_count,
                               std::string& error) {
  if (interface.empty() || interface.size() >= IFNAMSIZ) {
    return fail(OpenStatus::no_such_interface, error, "invalid CAN interface name '" + interface + "'", -1);
  }
  const int sock = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
  if (sock < 0) {
    if (errno == EAFNOSUPPORT || errno == EPROTONOSUPPORT) {
      return fail(
          OpenStatus::no_kernel_can_support, error,
          "this kernel has no CAN support (socket(PF_CAN): " + errno_text() +
              "); load the can and can-raw modules, or run the vcan suite in its VM (tests/vcan/run_vcan_suite.sh)",
          -1);
    }
    return fail(OpenStatus::failed, error, "socket(PF_CAN, SOCK_RAW, CAN_RAW) failed: " + errno_text(), -1);
  }
  ifreq ifr{};
  std::strncpy(ifr.ifr_name, interface.c_str(), IFNAMSIZ - 1);
  // ioctl and fcntl are variadic by their POSIX definition.
  if (::ioctl(sock, SIOCGIFINDEX, &ifr) != 0) {  // NOLINT(cppcoreguidelines-pro-type-vararg)
    return fail(OpenStatus::no_such_interface, error,
                "no CAN interface '" + interface + "' (" + errno_text() + "); for a virtual bus: ip link add dev " +
                    interface + " type vcan && ip link set up " + interface,
                sock);
  }
  const int index = ifr.ifr_ifindex;
  // NOLINTNEXTLINE(cppcoreguidelines-pro-type-vararg)
  if (::ioctl(sock, SIOCGIFHWADDR, &ifr) == 0 && ifr.ifr_hwaddr.sa_family != ARPHRD_CAN) {
    return fail(OpenStatus::not_can, error, "interface '" + interface + "' is not a CAN interface", sock);
  }
  // NOLINTNEXTLINE(cppcoreguidelines-pro-type-vararg)
  if (::ioctl(sock, SIOCGIFFLAGS, &ifr) != 0 || (ifr.ifr_flags & IFF_UP) == 0) {
    return fail(OpenStatus::interface_down, error,
                "CAN interface '" + interface + "' is down (ip link set up " + interface + ")", sock);
  }
  const int on = 1;
  if (::setsockopt(sock, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &on, sizeof on) != 0) {
    return fail(OpenStatus::failed, error, "CAN FD frames not available on '" + interface + "': " + errno_text(), sock);
  }
  if (filter_count > 0) {
    std::vector<can_filter> f(static_cast<std::size_t>(filter_count));
    for (int i = 0; i < filter_count; ++i) {
      // Standard-frame filters: the EFF bit in the mask makes extended frames with equal low bits not match.
      f[static_cast<std::size_t>(i)] = {filters[i].id, filters[i].mask | CAN_EFF_FLAG | CAN_RTR_FLAG};
    }
    if (::setsockopt(sock, SOL_CAN_RAW, CAN_RAW_FILTER, f.data(),
                     static_cast<socklen_t>(f.size() * sizeof(can_filter))) != 0) {
      return fail(OpenStatus::failed, error, "setting CAN receive filters failed: " + errno_text(), sock);
    }
  }
  const can_err_mask_t errors =
      CAN_ERR_BUSOFF | CAN_ERR_CRTL | CAN_ERR_RESTARTED | CAN_ERR_PROT | CAN_ERR_ACK | CAN_ERR_BUSERROR;
  if (::setsockopt(sock, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &errors, sizeof errors) != 0 ||
      ::setsockopt(sock, SOL_SOCKET, SO_TIMESTAMP, &on, sizeof on) != 0) {
    return fail(OpenStatus::failed, error, "socket options (error filter, timestamps) refused: " + errno_text(), sock);
  }
  const int flags = ::fcntl(sock, F_GETFL, 0);                         // NOLINT(cppcoreguidelines-pro-type-vararg)
  if (flags < 0 || ::fcntl(sock, F_SETFL, flags | O_NONBLOCK) != 0) {  // NOLINT(cppcoreguidelines-pro-type-vararg)
    return fail(OpenStatus::failed, error, "cannot make the CAN socket non-blocking: " + errno_text(), sock);
  }
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = index;
  // The sockets API takes every address family through sockaddr*.
  // NOLINTNEXTLINE(cppcoreguidelines-pro-type-reinterpret-cast)
  if (::bind(sock, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    return fail(OpenStatus::failed, error, "bind to '" + interface + "' failed: " + errno_text(), sock);
  }
  if (fd_ >= 0) ::close(fd_);
  fd_ = sock;
  error.clear();
  return OpenStatus::ok;
}

CanStatus SocketCanPort::send(const CanFrame& frame) {
  if (fd_ < 0 || !frame.is_valid()) return CanStatus::invalid_frame;
  canfd_frame out{};
  out.can_id = frame.id;
  out.len = frame.length;
  std::memcpy(out.data, frame.data, frame.length);
  std::size_t size = CAN_MTU;
  if (frame.fd) {
    out.flags = CANFD_BRS;
    size = CANFD_MTU;
  }
  const ssize_t n = ::write(fd_, &out, size);
  if (n == static_cast<ssize_t>(size)) {
    ++counters_.sent;
    return CanStatus::ok;
  }
  if (errno == EAGAIN || errno == ENOBUFS) {
    ++counters_.send_would_block;
    return CanStatus::tx_full;
  }
  if (errno == ENETDOWN) return CanStatus::bus_off;
  return CanStatus::invalid_frame;
}

bool SocketCanPort::read_socket(CanFrame& frame) {
  for (;;) {
    canfd_frame in{};
    iovec iov{&in, sizeof in};
    alignas(cmsghdr) char control[CMSG_SPACE(sizeof(timeval))];
    msghdr msg{};
    msg.msg_iov = &iov;
    msg.msg_iovlen = 1;
    msg.msg_control = control;
    msg.msg_controllen = sizeof control;
    const ssize_t n = ::recvmsg(fd_, &msg, 0);
    if (n < 0) return false;  // EAGAIN: nothing waiting (or an error: reported as nothing)
    if (n != static_cast<ssize_t>(CAN_MTU) && n != static_cast<ssize_t>(CANFD_MTU)) {
      ++counters_.truncated;
      continue;
    }
    if ((in.can_id & CAN_ERR_FLAG) != 0) {
      on_error_frame(in.can_id, in.data);
      continue;
    }
    frame = CanFrame{};
    // Extended and remote frames keep a marker above the 11-bit range: the application counts them unknown.
    frame.id = (in.can_id & (CAN_EFF_FLAG | CAN_RTR_FLAG)) != 0 ? 0x80000000u | (in.can_id & CAN_EFF_MASK)
                                                                : in.can_id & CAN_SFF_MASK;
    frame.fd = n == static_cast<ssize_t>(CANFD_MTU);
    frame.length = in.len <= (frame.fd ? CANFD_MAX_DLEN : CAN_MAX_DLEN) ? in.len : 0;
    std::memcpy(frame.data, in.data, frame.length);
    for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
      if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SCM_TIMESTAMP) {
        timeval tv{};
        std::memcpy(&tv, CMSG_DATA(c), sizeof tv);
        frame.timestamp_us = static_cast<std::uint64_t>(tv.tv_sec) * 1000000u + static_cast<std::uint64_t>(tv.tv_usec);
      }
    }
    ++counters_.received;
    return true;
  }
}

void SocketCanPort::on_error_frame(std::uint32_t can_id, const std::uint8_t* data) {
  ++counters_.error_frames;
  if ((can_id & CAN_ERR_BUSOFF) != 0) {
    state_ = BusState::bus_off;
  } else if ((can_id & CAN_ERR_RESTARTED) != 0) {
    state_ = BusState::error_active;
  } else if ((can_id & CAN_ERR_CRTL) != 0) {
    const bool passive = (data[1] & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) != 0;
    const bool active = (data[1] & CAN_ERR_CRTL_ACTIVE) != 0;
    if (passive)
      state_ = BusState::error_passive;
    else if (active)
      state_ = BusState::error_active;
  }
}

void SocketCanPort::push(const CanFrame& f) {
  if (count_ == kRing) {
    ++counters_.ring_overflows;  // the oldest frame is lost, counted
    head_ = (head_ + 1) % kRing;
    --count_;
  }
  ring_[(head_ + count_) % kRing] = f;
  ++count_;
}

CanStatus SocketCanPort::receive(CanFrame& frame) {
  if (count_ > 0) {
    frame = ring_[head_];
    head_ = (head_ + 1) % kRing;
    --count_;
    return CanStatus::ok;
  }
  if (fd_ < 0) return CanStatus::would_block;
  return read_socket(frame) ? CanStatus::ok : CanStatus::would_block;
}

bool SocketCanPort::wait_readable(std::uint64_t deadline_us) const {
  const std::uint64_t now = monotonic_now_us();
  if (now >= deadline_us) return false;
  const std::uint64_t wait = deadline_us - now;
  timespec ts{static_cast<time_t>(wait / 1000000u), static_cast<long>((wait % 1000000u) * 1000u)};
  pollfd p{fd_, POLLIN, 0};
  return ::ppoll(&p, 1, &ts, nullptr) > 0;
}

}  // namespace ntoa::hal
