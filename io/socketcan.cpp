#include "io/socketcan.hpp"

#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace orientd::io {

bool valid_ifname(const std::string& name) {
  if (name.empty() || name.size() >= IFNAMSIZ) return false;
  for (const char c : name)
    if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '.' || c == '-'))
      return false;
  return true;
}

CanSocket::~CanSocket() {
  if (fd_ >= 0) close(fd_);
}

std::string CanSocket::open(const std::string& ifname, bool fd) {
  if (!valid_ifname(ifname)) return "not a network interface name: '" + ifname + "'";
  const int s = socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (s < 0) return std::string("cannot open a CAN_RAW socket (") + std::strerror(errno) + "): is the can-raw module loaded?";
  ifreq ifr{};
  std::memcpy(ifr.ifr_name, ifname.c_str(), ifname.size() + 1);
  if (ioctl(s, SIOCGIFINDEX, &ifr) != 0) {
    const std::string e = std::strerror(errno);
    close(s);
    return "no CAN interface " + ifname + " (" + e + ")";
  }
  if (fd) {
    const int on = 1;
    if (setsockopt(s, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &on, sizeof on) != 0) {
      const std::string e = std::strerror(errno);
      close(s);
      return "CAN FD not available on " + ifname + " (" + e + "): set its MTU to 72 or use can.fd = false";
    }
  }
  // Only transmit here: receive nothing (time sync and commands are a separate socket).
  setsockopt(s, SOL_CAN_RAW, CAN_RAW_FILTER, nullptr, 0);
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifr.ifr_ifindex;
  if (bind(s, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    const std::string e = std::strerror(errno);
    close(s);
    return "cannot bind to " + ifname + " (" + e + ")";
  }
  fd_ = s;
  fd_frames_ = fd;
  return {};
}

CanSocket::Write CanSocket::write(const CanFrame& f) noexcept {
  ssize_t n = 0;
  std::size_t want = 0;
  if (f.fd) {
    if (!fd_frames_) return last_errno_ = EINVAL, Write::kError;
    canfd_frame cf{};
    cf.can_id = f.id | (f.extended ? CAN_EFF_FLAG : 0u);
    cf.len = f.len;
    cf.flags = CANFD_BRS;
    std::memcpy(cf.data, f.data.data(), f.len);
    want = sizeof cf;
    n = ::write(fd_, &cf, want);
  } else {
    can_frame cf{};
    cf.can_id = f.id | (f.extended ? CAN_EFF_FLAG : 0u);
    cf.len = f.len;
    std::memcpy(cf.data, f.data.data(), f.len);
    want = sizeof cf;
    n = ::write(fd_, &cf, want);
  }
  if (n == static_cast<ssize_t>(want)) return Write::kOk;
  last_errno_ = n < 0 ? errno : EIO;
  if (n < 0 && (errno == ENOBUFS || errno == EAGAIN)) return Write::kQueueFull;
  return Write::kError;
}

}  // namespace orientd::io
