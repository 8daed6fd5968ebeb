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

namespace {

// A non-blocking CAN_RAW socket bound to `ifname`, configured by `setup(fd)` before the bind
// (which returns "" or why it failed). Returns the fd, or -1 with `err` set.
template <class Setup>
int open_bound(const std::string& ifname, std::string& err, Setup&& setup) {
  if (!valid_ifname(ifname)) return err = "not a network interface name: '" + ifname + "'", -1;
  const int s = socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (s < 0) return err = std::string("cannot open a CAN_RAW socket (") + std::strerror(errno) + "): is the can-raw module loaded?", -1;
  ifreq ifr{};
  std::memcpy(ifr.ifr_name, ifname.c_str(), ifname.size() + 1);
  if (ioctl(s, SIOCGIFINDEX, &ifr) != 0) err = "no CAN interface " + ifname + " (" + std::strerror(errno) + ")";
  if (err.empty()) err = setup(s);
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifr.ifr_ifindex;
  if (err.empty() && bind(s, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0)
    err = "cannot bind to " + ifname + " (" + std::strerror(errno) + ")";
  if (!err.empty()) return close(s), -1;
  return s;
}

}  // namespace

Status CanSocket::open(const std::string& ifname, bool fd) {
  std::string err;
  fd_.reset();
  fd_.reset(open_bound(ifname, err, [&](int s) -> std::string {
    const int on = 1;
    if (fd && setsockopt(s, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &on, sizeof on) != 0)
      return "CAN FD not available on " + ifname + " (" + std::strerror(errno) + "): set its MTU to 72 or use can.fd = false";
    // Only transmit here: receive nothing (time sync and commands are a separate socket).
    setsockopt(s, SOL_CAN_RAW, CAN_RAW_FILTER, nullptr, 0);
    return {};
  }));
  fd_frames_ = fd;
  return err.empty() ? Status() : Status::failure(err);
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
    n = ::write(fd_.get(), &cf, want);
  } else {
    can_frame cf{};
    cf.can_id = f.id | (f.extended ? CAN_EFF_FLAG : 0u);
    cf.len = f.len;
    std::memcpy(cf.data, f.data.data(), f.len);
    want = sizeof cf;
    n = ::write(fd_.get(), &cf, want);
  }
  if (n == static_cast<ssize_t>(want)) return Write::kOk;
  last_errno_ = n < 0 ? errno : EIO;
  if (n < 0 && (errno == ENOBUFS || errno == EAGAIN)) return Write::kQueueFull;
  return Write::kError;
}

Status CanReceiver::open(const std::string& ifname, std::span<const std::uint32_t> only_ids) {
  std::string err;
  fd_.reset();
  constexpr std::size_t kMaxIds = 16;
  if (only_ids.size() > kMaxIds) return Status::failure("at most 16 receive IDs");
  fd_.reset(open_bound(ifname, err, [&](int s) -> std::string {
    const int on = 1;
    int rc = setsockopt(s, SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof on);
    rc |= setsockopt(s, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof on);
    if (only_ids.empty()) {
      const can_err_mask_t errors = CAN_ERR_MASK;  // every error class: bus-off, controller, protocol, ...
      rc |= setsockopt(s, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &errors, sizeof errors);
    } else {
      // Exact standard IDs: the mask covers the ID, the extended flag and the remote flag.
      can_filter filters[kMaxIds];
      for (std::size_t i = 0; i < only_ids.size(); ++i)
        filters[i] = {only_ids[i] & CAN_SFF_MASK, CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG};
      rc |= setsockopt(s, SOL_CAN_RAW, CAN_RAW_FILTER, filters, static_cast<socklen_t>(sizeof(can_filter) * only_ids.size()));
    }
    if (rc != 0) return "cannot configure the receive socket on " + ifname + " (" + std::strerror(errno) + ")";
    return {};
  }));
  return err.empty() ? Status() : Status::failure(err);
}

CanReceiver::Read CanReceiver::read(CanFrame& out, std::uint32_t& error_class, std::uint32_t& kernel_drops,
                                    std::int64_t& rx_realtime_ns) noexcept {
  can_frame cf{};
  iovec iov{&cf, sizeof cf};
  alignas(cmsghdr) char control[CMSG_SPACE(sizeof(std::uint32_t)) + CMSG_SPACE(sizeof(timespec))];
  msghdr msg{};
  msg.msg_iov = &iov;
  msg.msg_iovlen = 1;
  msg.msg_control = control;
  msg.msg_controllen = sizeof control;
  const ssize_t n = recvmsg(fd_.get(), &msg, MSG_DONTWAIT);
  if (n < 0) return errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR ? Read::kNone : Read::kError;
  rx_realtime_ns = 0;
  for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c; c = CMSG_NXTHDR(&msg, c)) {
    if (c->cmsg_level != SOL_SOCKET) continue;
    if (c->cmsg_type == SO_RXQ_OVFL) std::memcpy(&kernel_drops, CMSG_DATA(c), sizeof kernel_drops);
    if (c->cmsg_type == SO_TIMESTAMPNS) {
      timespec ts{};
      std::memcpy(&ts, CMSG_DATA(c), sizeof ts);
      rx_realtime_ns = static_cast<std::int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
    }
  }
  if (n != static_cast<ssize_t>(sizeof cf)) return Read::kError;  // not a classic frame (FD is not enabled here)
  if (cf.can_id & CAN_ERR_FLAG) {
    error_class = cf.can_id & CAN_ERR_MASK;
    out = CanFrame{};  // the error's details (controller status in data[1], ...)
    out.len = cf.len > 8 ? 8 : cf.len;
    std::memcpy(out.data.data(), cf.data, out.len);
    return Read::kErrorFrame;
  }
  out = CanFrame{};
  out.extended = (cf.can_id & CAN_EFF_FLAG) != 0;
  out.id = cf.can_id & (out.extended ? CAN_EFF_MASK : CAN_SFF_MASK);
  out.len = cf.len > 8 ? 8 : cf.len;
  if (cf.can_id & CAN_RTR_FLAG) out.len = 0;
  std::memcpy(out.data.data(), cf.data, out.len);
  return Read::kFrame;
}

}  // namespace orientd::io
