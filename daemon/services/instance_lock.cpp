#include "daemon/services/instance_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <utility>

namespace orientd {

Status InstanceLock::take(const std::string& path) {
  const std::string lock = path + ".lock";
  io::UniqueFd owned(open(lock.c_str(), O_RDWR | O_CREAT | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC, 0644));
  const int fd = owned.get();
  if (fd < 0) return Status::failure("cannot open " + lock + ": " + std::strerror(errno));
  struct stat st {};
  if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) return Status::failure(lock + " is not a regular file");
  if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int e = errno;
    char buf[32] = {};
    const ssize_t n = pread(fd, buf, sizeof buf - 1, 0);
    if (e != EWOULDBLOCK) return Status::failure("cannot lock " + lock + ": " + std::strerror(e));
    const long pid = n > 0 ? std::strtol(buf, nullptr, 10) : 0;
    return Status::failure("another orientd" + (pid > 0 ? " (pid " + std::to_string(pid) + ")" : std::string()) +
                           " is running with " + path + " (it holds " + lock + ")");
  }
  const std::string pid = std::to_string(static_cast<long>(getpid())) + "\n";
  if (ftruncate(fd, 0) != 0 || pwrite(fd, pid.data(), pid.size(), 0) != static_cast<ssize_t>(pid.size())) {
    // The lock holds without the pid; a second instance then says "another orientd" unnamed.
  }
  fd_ = std::move(owned);
  return {};
}

}  // namespace orientd
