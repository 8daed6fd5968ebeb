// `orientd status`: the running daemon answers on a Unix stream socket, as chronyd does for
// chronyc. The client sends one line ("text" or "json") and reads the answer until EOF.
// The server side runs in housekeeping (never on a real-time thread); a client that does not
// send its request within 200 ms is dropped.
#pragma once

#include <sys/types.h>

#include <functional>
#include <string>

namespace orientd {

class StatusServer {
 public:
  StatusServer() = default;
  ~StatusServer();
  StatusServer(const StatusServer&) = delete;
  StatusServer& operator=(const StatusServer&) = delete;

  // Binds and listens at `path`. A dead socket left there is replaced; a live one (another
  // orientd) or anything that is not a socket is refused. "" on success, else why.
  std::string open(const std::string& path);
  int fd() const { return fd_; }
  // Accepts one pending client and answers it with render(json).
  void serve_one(const std::function<std::string(bool json)>& render);
  std::uint64_t served() const { return served_; }

 private:
  int fd_ = -1;
  std::string path_;
  dev_t dev_ = 0;  // the bound socket file: the destructor removes only this one
  ino_t ino_ = 0;
  std::uint64_t served_ = 0;
};

// Client: asks the daemon at `path`; true with its answer, or false with why.
bool query_status(const std::string& path, bool json, std::string& answer, std::string& why);
// `orientd status`: returns 0 and prints the answer, or 1 with a reason.
int run_status_command(const std::string& path, bool json);

}  // namespace orientd
