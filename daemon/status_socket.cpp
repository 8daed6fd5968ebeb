#include "daemon/status_socket.hpp"

#include <fcntl.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace orientd {
namespace {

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
  if (fd_ >= 0) {
    close(fd_);
    // Only the socket this server bound: if another process has replaced it since, it stays.
    struct stat st {};
    if (lstat(path_.c_str(), &st) == 0 && S_ISSOCK(st.st_mode) && st.st_dev == dev_ && st.st_ino == ino_) unlink(path_.c_str());
  }
}

std::string StatusServer::open(const std::string& path) {
  sockaddr_un a;
  if (!make_address(path, a)) return "status socket path too long or empty: " + path;
  const int fd = socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  if (fd < 0) return std::string("status socket: ") + std::strerror(errno);
  // Only a socket is ever removed here, and only a dead one (left by a killed daemon): a live
  // one belongs to another orientd, and anything else at the path is not ours.
  struct stat st {};
  if (lstat(path.c_str(), &st) == 0) {
    if (!S_ISSOCK(st.st_mode)) {
      close(fd);
      return "refusing to replace " + path + ": it exists and is not a socket";
    }
    const int probe = socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
    const bool live = probe >= 0 && connect(probe, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
    if (probe >= 0) close(probe);
    if (live) {
      close(fd);
      return path + " is served by another running orientd (stop it, or give this one another status.socket)";
    }
    unlink(path.c_str());
  }
  if (bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 || listen(fd, 8) != 0) {
    const std::string e = std::strerror(errno);
    close(fd);
    return "cannot listen on " + path + ": " + e;
  }
  chmod(path.c_str(), 0660);
  if (lstat(path.c_str(), &st) == 0) dev_ = st.st_dev, ino_ = st.st_ino;
  fd_ = fd;
  path_ = path;
  return {};
}

void StatusServer::serve_one(const std::function<std::string(bool json)>& render) {
  const int c = accept4(fd_, nullptr, nullptr, SOCK_CLOEXEC);
  if (c < 0) return;
  set_timeouts(c, 200);
  char req[64];
  const ssize_t n = recv(c, req, sizeof req - 1, 0);
  if (n > 0) {
    req[n] = '\0';
    const bool json = std::strncmp(req, "json", 4) == 0;
    const std::string answer = render(json);
    std::size_t done = 0;
    while (done < answer.size()) {
      const ssize_t w = send(c, answer.data() + done, answer.size() - done, MSG_NOSIGNAL);
      if (w <= 0) break;
      done += static_cast<std::size_t>(w);
    }
    ++served_;
  }
  close(c);
}

bool query_status(const std::string& path, bool json, std::string& answer, std::string& why) {
  answer.clear();
  sockaddr_un a;
  if (!make_address(path, a)) return why = "bad socket path " + path, false;
  const int fd = socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return why = std::strerror(errno), false;
  set_timeouts(fd, 2000);
  if (connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    why = "cannot reach the daemon at " + path + ": " + std::strerror(errno) + " (is it running? see status.socket)";
    close(fd);
    return false;
  }
  const char* req = json ? "json\n" : "text\n";
  if (send(fd, req, std::strlen(req), MSG_NOSIGNAL) < 0) {
    why = std::strerror(errno);
    close(fd);
    return false;
  }
  char buf[4096];
  ssize_t n;
  while ((n = recv(fd, buf, sizeof buf, 0)) > 0) answer.append(buf, static_cast<std::size_t>(n));
  close(fd);
  if (answer.empty()) return why = "no answer from " + path, false;
  return true;
}

int run_status_command(const std::string& path, bool json) {
  std::string answer, why;
  if (!query_status(path, json, answer, why)) return std::fprintf(stderr, "orientd status: %s\n", why.c_str()), 1;
  std::fwrite(answer.data(), 1, answer.size(), stdout);
  return 0;
}

}  // namespace orientd
