// The one owner of a file descriptor in orientd: closes it when destroyed or replaced, moves,
// never copies. Every class that holds a descriptor of its own keeps it in one of these (a
// descriptor that belongs to a library, such as libgpiod's event fd, is only borrowed).
#pragma once

#include <unistd.h>

#include <utility>

namespace orientd::io {

class UniqueFd {
 public:
  UniqueFd() = default;
  explicit UniqueFd(int fd) noexcept : fd_(fd) {}
  ~UniqueFd() { reset(); }
  UniqueFd(UniqueFd&& o) noexcept : fd_(o.release()) {}
  UniqueFd& operator=(UniqueFd&& o) noexcept {
    if (this != &o) reset(o.release());
    return *this;
  }
  UniqueFd(const UniqueFd&) = delete;
  UniqueFd& operator=(const UniqueFd&) = delete;

  int get() const noexcept { return fd_; }
  bool valid() const noexcept { return fd_ >= 0; }
  // Closes the descriptor held, if any, and holds `fd` (-1: none).
  void reset(int fd = -1) noexcept {
    if (fd_ >= 0 && fd_ != fd) ::close(fd_);
    fd_ = fd;
  }
  // Gives the descriptor up, not closed (-1 after).
  [[nodiscard]] int release() noexcept { return std::exchange(fd_, -1); }
  // Holds `fd` and gives the old descriptor up, not closed: the caller closes it elsewhere (the
  // output thread adopts a re-opened CAN socket this way and leaves the close to another thread).
  [[nodiscard]] int exchange(int fd) noexcept { return std::exchange(fd_, fd); }

 private:
  int fd_ = -1;
};

}  // namespace orientd::io
