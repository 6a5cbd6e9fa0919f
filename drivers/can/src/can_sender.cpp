#include "plv/drivers/can_sender.hpp"

#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace plv::drivers {

std::unique_ptr<CanRawSender> CanRawSender::open(const std::string& interface, bool fd, std::string* error) {
  auto fail = [&](const char* what, int err, int sock) {
    if (sock >= 0) ::close(sock);
    if (error != nullptr) *error = "CAN sender on '" + interface + "': " + what + ": " + std::strerror(err);
    return std::unique_ptr<CanRawSender>();
  };
  if (interface.empty() || interface.size() >= IFNAMSIZ) return fail("bad interface name", EINVAL, -1);
  const int s = ::socket(PF_CAN, SOCK_RAW | SOCK_CLOEXEC, CAN_RAW);
  if (s < 0) return fail("socket(PF_CAN, SOCK_RAW, CAN_RAW)", errno, -1);
  ifreq ifr{};
  std::strncpy(ifr.ifr_name, interface.c_str(), IFNAMSIZ - 1);
  if (::ioctl(s, SIOCGIFINDEX, &ifr) < 0) return fail("unknown network interface", errno, s);
  if (fd) {
    const int on = 1;
    if (::setsockopt(s, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &on, sizeof on) < 0) {
      return fail("setsockopt(CAN_RAW_FD_FRAMES)", errno, s);
    }
  }
  // The sender receives nothing.
  if (::setsockopt(s, SOL_CAN_RAW, CAN_RAW_FILTER, nullptr, 0) < 0) return fail("setsockopt(CAN_RAW_FILTER)", errno, s);
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifr.ifr_ifindex;
  if (::bind(s, reinterpret_cast<sockaddr*>(&addr), sizeof addr) < 0) return fail("bind", errno, s);
  return std::unique_ptr<CanRawSender>(new CanRawSender(s, interface));
}

CanRawSender::~CanRawSender() { ::close(fd_); }

bool CanRawSender::send(const canimu::Frame& f, std::string* error) {
  canfd_frame raw{};
  raw.can_id = f.can_id;
  raw.len = f.len;
  const std::size_t max_len = f.fd ? CANFD_MAX_DLEN : CAN_MAX_DLEN;
  if (f.len > max_len) {
    if (error != nullptr) *error = "CAN sender on '" + interface_ + "': frame longer than its type allows";
    return false;
  }
  std::memcpy(raw.data, f.data.data(), f.len);
  const std::size_t n = f.fd ? CANFD_MTU : CAN_MTU;
  for (int attempt = 0; attempt < 50; ++attempt) {
    const ssize_t w = ::write(fd_, &raw, n);
    if (w == static_cast<ssize_t>(n)) return true;
    if (w < 0 && errno == ENOBUFS) {
      ++queue_full_waits_;
      pollfd p{fd_, POLLOUT, 0};
      ::poll(&p, 1, 1);
      continue;
    }
    if (w < 0 && errno == EINTR) continue;
    if (error != nullptr) {
      *error = "CAN sender on '" + interface_ + "': write: " + (w < 0 ? std::strerror(errno) : "short write");
    }
    return false;
  }
  if (error != nullptr) *error = "CAN sender on '" + interface_ + "': transmit queue full for 50 ms";
  return false;
}

}  // namespace plv::drivers
