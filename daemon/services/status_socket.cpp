#include "daemon/services/status_socket.hpp"

#include <fcntl.h>
#include <sys/epoll.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <utility>

namespace orientd {
namespace {

constexpr std::uint64_t kListenTag = ~std::uint64_t{0};  // epoll data of the listening socket

bool make_address(const std::string& path, sockaddr_un& a) {
  std::memset(&a, 0, sizeof a);
  a.sun_family = AF_UNIX;
  if (path.empty() || path.size() >= sizeof a.sun_path) return false;
  std::memcpy(a.sun_path, path.c_str(), path.size() + 1);
  return true;
}

void set_timeouts(int fd, int ms) {
  timeval tv{ms / 1000, (ms % 1000) * 1000};
  setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  setsockopt(fd, SOL_SOCKET, SO_SNDTIMEO, &tv, sizeof tv);
}

}  // namespace

StatusServer::~StatusServer() {
  // The clients and the epoll set close with their members; the listening socket first here, so
  // that its file is removed only once nothing listens on it.
  if (fd_.valid()) {
    fd_.reset();
    // Only the socket this server bound: if another process has replaced it since, it stays.
    struct stat st {};
    if (lstat(path_.c_str(), &st) == 0 && S_ISSOCK(st.st_mode) && st.st_dev == dev_ && st.st_ino == ino_) unlink(path_.c_str());
  }
}

Status StatusServer::open(const std::string& path) {
  sockaddr_un a;
  if (!make_address(path, a)) return Status::failure("status socket path too long or empty: " + path);
  io::UniqueFd owned(socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0));
  const int fd = owned.get();
  if (fd < 0) return Status::failure(std::string("status socket: ") + std::strerror(errno));
  // Only a socket is ever removed here, and only a dead one (left by a killed daemon): a live
  // one belongs to another orientd, and anything else at the path is not ours.
  struct stat st {};
  if (lstat(path.c_str(), &st) == 0) {
    if (!S_ISSOCK(st.st_mode)) {
      return Status::failure("refusing to replace " + path + ": it exists and is not a socket");
    }
    const io::UniqueFd probe(socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0));
    const bool live = probe.valid() && connect(probe.get(), reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
    if (live) {
      return Status::failure(path + " is served by another running orientd (stop it, or give this one another status.socket)");
    }
    unlink(path.c_str());
  }
  if (bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 || listen(fd, SOMAXCONN) != 0) {
    return Status::failure("cannot listen on " + path + ": " + std::strerror(errno));
  }
  chmod(path.c_str(), 0660);
  if (lstat(path.c_str(), &st) == 0) dev_ = st.st_dev, ino_ = st.st_ino;
  fd_ = std::move(owned);
  path_ = path;
  epoll_fd_.reset(epoll_create1(EPOLL_CLOEXEC));
  epoll_event ev{};
  ev.events = EPOLLIN;
  ev.data.u64 = kListenTag;
  if (!epoll_fd_.valid() || epoll_ctl(epoll_fd_.get(), EPOLL_CTL_ADD, fd_.get(), &ev) != 0)
    return Status::failure(std::string("status socket: epoll: ") + std::strerror(errno));  // the destructor cleans up
  return {};
}

std::size_t StatusServer::clients() const {
  std::size_t n = 0;
  for (const auto& c : clients_) n += c.fd.valid() ? 1 : 0;
  return n;
}

void StatusServer::serve(Timestamp now, const std::function<std::string(bool json)>& render) {
  if (!epoll_fd_.valid()) return;
  epoll_event ev[kMaxClients + 1];
  const int n = epoll_wait(epoll_fd_.get(), ev, static_cast<int>(kMaxClients + 1), 0);
  for (int i = 0; i < n; ++i) {
    const std::uint64_t tag = ev[i].data.u64;  // 64 bits on every architecture; size_t is 32 on armhf
    if (tag == kListenTag) {
      accept_pending(now);
    } else if (tag < clients_.size()) {
      const auto slot = static_cast<std::size_t>(tag);
      if (clients_[slot].fd.valid()) on_ready(slot, ev[i].events, render);
    }
  }
  for (std::size_t i = 0; i < clients_.size(); ++i)
    if (clients_[i].fd.valid() && now >= clients_[i].deadline) finish(i, false);
}

void StatusServer::accept_pending(Timestamp now) {
  // Bounded per call, so a flood of connections cannot hold the supervisor either.
  for (std::size_t k = 0; k < 4 * kMaxClients; ++k) {
    const int c = accept4(fd_.get(), nullptr, nullptr, SOCK_CLOEXEC | SOCK_NONBLOCK);
    if (c < 0) return;  // EAGAIN: none left (or a transient error: the next call retries)
    std::size_t slot = clients_.size();
    for (std::size_t i = 0; i < clients_.size(); ++i)
      if (!clients_[i].fd.valid()) { slot = i; break; }
    if (slot == clients_.size()) {  // all taken: the longest waiting client makes room
      slot = 0;
      for (std::size_t i = 1; i < clients_.size(); ++i)
        if (clients_[i].order < clients_[slot].order) slot = i;
      finish(slot, false);
    }
    Client& cl = clients_[slot];
    cl.fd.reset(c);
    cl.deadline = now + kClientTime;
    cl.order = ++accepted_;
    cl.got = 0;
    cl.answer.clear();
    cl.sent = 0;
    epoll_event ev{};
    ev.events = EPOLLIN | EPOLLRDHUP;
    ev.data.u64 = slot;
    if (epoll_ctl(epoll_fd_.get(), EPOLL_CTL_ADD, c, &ev) != 0) finish(slot, false);
  }
}

void StatusServer::on_ready(std::size_t slot, std::uint32_t events, const std::function<std::string(bool json)>& render) {
  Client& c = clients_[slot];
  if (!c.answer.empty()) {  // answering: more room in the socket, or the client went away
    if (events & (EPOLLERR | EPOLLHUP)) return finish(slot, false);
    return send_some(slot);
  }
  const ssize_t n = recv(c.fd.get(), c.request.data() + c.got, c.request.size() - 1 - c.got, 0);
  if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)) return;
  if (n < 0 || (n == 0 && c.got == 0)) return finish(slot, false);  // error, or closed without asking
  c.got += static_cast<std::size_t>(n);
  const bool complete = n == 0 || c.got == c.request.size() - 1 || std::memchr(c.request.data(), '\n', c.got) != nullptr;
  if (!complete) return;
  const bool json = c.got >= 4 && std::memcmp(c.request.data(), "json", 4) == 0;
  c.answer = render(json);
  if (c.answer.empty()) c.answer = "\n";
  c.sent = 0;
  epoll_event ev{};
  ev.events = EPOLLOUT;
  ev.data.u64 = slot;
  epoll_ctl(epoll_fd_.get(), EPOLL_CTL_MOD, c.fd.get(), &ev);
  send_some(slot);
}

void StatusServer::send_some(std::size_t slot) {
  Client& c = clients_[slot];
  while (c.sent < c.answer.size()) {
    const ssize_t w = send(c.fd.get(), c.answer.data() + c.sent, c.answer.size() - c.sent, MSG_NOSIGNAL | MSG_DONTWAIT);
    if (w < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)) return;  // wait for EPOLLOUT
    if (w <= 0) return finish(slot, false);
    c.sent += static_cast<std::size_t>(w);
  }
  finish(slot, true);
}

void StatusServer::finish(std::size_t slot, bool answered) {
  Client& c = clients_[slot];
  if (!c.fd.valid()) return;
  epoll_ctl(epoll_fd_.get(), EPOLL_CTL_DEL, c.fd.get(), nullptr);
  c.fd.reset();
  c.answer.clear();
  ++(answered ? served_ : dropped_);
}

Status query_status(const std::string& path, bool json, std::string& answer) {
  answer.clear();
  sockaddr_un a;
  if (!make_address(path, a)) return Status::failure("bad socket path " + path);
  const io::UniqueFd owned(socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0));
  const int fd = owned.get();
  if (fd < 0) return Status::failure(std::strerror(errno));
  set_timeouts(fd, 2000);
  if (connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    return Status::failure("cannot reach the daemon at " + path + ": " + std::strerror(errno) + " (is it running? see status.socket)");
  }
  const char* req = json ? "json\n" : "text\n";
  if (send(fd, req, std::strlen(req), MSG_NOSIGNAL) < 0) {
    return Status::failure(std::strerror(errno));
  }
  char buf[4096];
  ssize_t n;
  while ((n = recv(fd, buf, sizeof buf, 0)) > 0) answer.append(buf, static_cast<std::size_t>(n));
  if (answer.empty()) return Status::failure("no answer from " + path);
  return {};
}

int run_status_command(const std::string& path, bool json) {
  std::string answer;
  if (const Status s = query_status(path, json, answer); !s) return std::fprintf(stderr, "orientd status: %s\n", s.message().c_str()), 1;
  std::fwrite(answer.data(), 1, answer.size(), stdout);
  return 0;
}

}  // namespace orientd
