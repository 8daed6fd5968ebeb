// One daemon per status socket and state file: an exclusive flock(2) on `<path>.lock` beside
// each, taken before the daemon touches either, and held until the process exits (the kernel
// drops it however the process ends, so a killed daemon never leaves a stale lock). The file
// holds the holder's pid, so a second instance can name it. The lock file itself is opened
// without following symlinks and is never removed (removing it would race a starting daemon).
#pragma once

#include <string>

#include "io/unique_fd.hpp"
#include "pipeline/status.hpp"

namespace orientd {

class InstanceLock {
 public:
  InstanceLock() = default;
  InstanceLock(const InstanceLock&) = delete;
  InstanceLock& operator=(const InstanceLock&) = delete;

  // Takes the lock for `path` (the file locked is path + ".lock"). Success on success, or a failure saying why,
  // naming the holder's pid when another process has it.
  Status take(const std::string& path);

 private:
  io::UniqueFd fd_;
};

}  // namespace orientd
