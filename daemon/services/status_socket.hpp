// `orientd status`: the running daemon answers on a Unix stream socket, as chronyd does for
// chronyc. The client sends one line ("text" or "json") and reads the answer until EOF.
// The server side runs in the supervisor (never on a real-time thread) and never waits for a
// client: every socket is non-blocking, up to kMaxClients are served at once, each must send its
// request and take its answer within kClientTime, and when all slots are taken the longest
// waiting client is dropped for the new one. So idle or slow clients cost a slot each, never
// the thread's time.
#pragma once

#include <sys/types.h>

#include <array>
#include <cstdint>
#include <functional>
#include <string>

#include "io/unique_fd.hpp"
#include "pipeline/time.hpp"
#include "pipeline/status.hpp"

namespace orientd {

class StatusServer {
 public:
  static constexpr std::size_t kMaxClients = 16;
  static constexpr Duration kClientTime = Duration::from_ms(500);

  StatusServer() = default;
  ~StatusServer();
  StatusServer(const StatusServer&) = delete;
  StatusServer& operator=(const StatusServer&) = delete;

  // Binds and listens at `path`. A dead socket left there is replaced; a live one (another
  // orientd) or anything that is not a socket is refused. Success on success, or a failure saying why.
  Status open(const std::string& path);
  // Readable (POLLIN) when a client connects or a client's socket is ready; -1 before open().
  int fd() const { return epoll_fd_.get(); }
  // Accepts, reads, answers and times out whatever is ready at `now`; never blocks. Call it when
  // fd() is readable and at least every few tens of ms, so late clients are dropped on time.
  void serve(Timestamp now, const std::function<std::string(bool json)>& render);
  std::uint64_t served() const { return served_; }
  // Clients closed without an answer: timed out, dropped for a newer one, or failed.
  std::uint64_t dropped() const { return dropped_; }
  std::size_t clients() const;

 private:
  struct Client {
    io::UniqueFd fd;
    Timestamp deadline;
    std::uint64_t order = 0;  // accept order: the lowest is the longest waiting
    std::size_t got = 0;
    std::array<char, 64> request{};
    std::string answer;       // once the request is complete
    std::size_t sent = 0;
  };
  void accept_pending(Timestamp now);
  void on_ready(std::size_t slot, std::uint32_t events, const std::function<std::string(bool json)>& render);
  void send_some(std::size_t slot);
  void finish(std::size_t slot, bool answered);

  io::UniqueFd fd_;        // the listening socket
  io::UniqueFd epoll_fd_;  // the listening socket and every client
  std::string path_;
  dev_t dev_ = 0;  // the bound socket file: the destructor removes only this one
  ino_t ino_ = 0;
  std::array<Client, kMaxClients> clients_{};
  std::uint64_t accepted_ = 0;
  std::uint64_t served_ = 0;
  std::uint64_t dropped_ = 0;
};

// Client: asks the daemon at `path`; true with its answer, or false with why.
Status query_status(const std::string& path, bool json, std::string& answer);
// `orientd status`: returns 0 and prints the answer, or 1 with a reason.
int run_status_command(const std::string& path, bool json);

}  // namespace orientd
