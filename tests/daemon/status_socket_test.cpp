// The status socket and the instance lock never touch what is not theirs: a file at the socket's
// path is refused, a live socket (another daemon's) is refused and survives, a dead one is
// replaced, and a server removes only the socket it bound. A second lock on the same path is
// refused with the holder's pid. Idle and slow clients cost the serving thread no time.
#include <gtest/gtest.h>

#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <thread>
#include <vector>

#include "daemon/rt/clock.hpp"
#include "daemon/services/instance_lock.hpp"
#include "daemon/services/status_socket.hpp"
#include "temp_files.hpp"

using namespace orientd;
using orientd::test::first_line;
using orientd::test::temp_dir;

namespace {


// A socket file with nobody listening, as a killed daemon leaves it.
void make_dead_socket(const std::string& path) {
  const int fd = socket(AF_UNIX, SOCK_STREAM, 0);
  ASSERT_GE(fd, 0);
  sockaddr_un a{};
  a.sun_family = AF_UNIX;
  std::strncpy(a.sun_path, path.c_str(), sizeof a.sun_path - 1);
  ASSERT_EQ(bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  close(fd);
}

}  // namespace

TEST(StatusSocket, RegularFileAtThePathIsRefusedAndKept) {
  const std::string path = temp_dir("status_file") + "/status.sock";
  { std::ofstream(path) << "precious\n"; }
  StatusServer s;
  const std::string e = s.open(path).message();
  EXPECT_NE(e.find("not a socket"), std::string::npos) << e;
  EXPECT_TRUE(std::filesystem::is_regular_file(path));
}

TEST(StatusSocket, LiveSocketIsRefusedAndSurvivesTheSecondServer) {
  const std::string path = temp_dir("status_live") + "/status.sock";
  StatusServer first;
  ASSERT_TRUE(first.open(path).ok());
  {
    StatusServer second;
    const std::string e = second.open(path).message();
    EXPECT_NE(e.find("another running orientd"), std::string::npos) << e;
  }
  EXPECT_TRUE(std::filesystem::is_socket(path));
  // The first still answers (the refused server's probe connection costs it one empty accept).
  std::string answer, why;
  std::atomic<bool> done{false};
  bool ok = false;
  std::thread client([&] {
    const Status s = query_status(path, false, answer);
    ok = s.ok(), why = s.message();
    done.store(true);
  });
  while (!done.load()) {
    first.serve(monotonic_now(), [](bool) { return std::string("first\n"); });
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  client.join();
  EXPECT_TRUE(ok) << why;
  EXPECT_EQ(answer, "first\n");
}

TEST(StatusSocket, DeadSocketIsReplacedAndOnlyOursIsRemoved) {
  const std::string d = temp_dir("status_dead");
  const std::string path = d + "/status.sock";
  make_dead_socket(path);
  auto a = std::make_unique<StatusServer>();
  ASSERT_TRUE(a->open(path).ok());
  // Someone else's socket replaces ours at the path: a's destructor must leave it.
  ASSERT_EQ(unlink(path.c_str()), 0);
  make_dead_socket(path);
  a.reset();
  EXPECT_TRUE(std::filesystem::is_socket(path));
}

TEST(InstanceLock, SecondHolderIsRefusedWithThePid) {
  const std::string path = temp_dir("instance_lock") + "/status.sock";
  InstanceLock first;
  ASSERT_TRUE(first.take(path).ok());
  InstanceLock second;
  const std::string e = second.take(path).message();
  EXPECT_NE(e.find("pid " + std::to_string(getpid())), std::string::npos) << e;
  // A symlink planted as the lock file is not followed.
  const std::string other = temp_dir("instance_lock_link") + "/x";
  { std::ofstream(other + ".target") << "precious\n"; }
  std::filesystem::create_symlink(other + ".target", other + ".lock");
  InstanceLock third;
  EXPECT_FALSE(third.take(other).ok());
  EXPECT_EQ(first_line(other + ".target"), "precious");
}

namespace {

// Serves `server` as the supervisor does (poll with a 20 ms timeout, then serve) until stopped.
class ServingThread {
 public:
  explicit ServingThread(StatusServer& s) : thread_([this, &s] {
      while (!stop_.load()) {
        pollfd p{s.fd(), POLLIN, 0};
        poll(&p, 1, 20);
        s.serve(monotonic_now(), [](bool json) { return std::string(json ? "{}\n" : "answer\n"); });
      }
    }) {}
  ~ServingThread() { stop(); }
  void stop() {
    stop_.store(true);
    if (thread_.joinable()) thread_.join();
  }

 private:
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

int connect_idle(const std::string& path) {
  const int fd = socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  sockaddr_un a{};
  a.sun_family = AF_UNIX;
  std::strncpy(a.sun_path, path.c_str(), sizeof a.sun_path - 1);
  if (fd >= 0 && connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    close(fd);
    return -1;
  }
  return fd;
}

}  // namespace

// 100 clients that connect and never ask hold the server for no time: a real `orientd status`
// query made after them is answered at once (before the fix each idle one held it 200 ms).
TEST(StatusSocket, HundredIdleClientsDoNotDelayARealOne) {
  const std::string path = temp_dir("status_idle") + "/status.sock";
  StatusServer s;
  ASSERT_TRUE(s.open(path).ok());
  ServingThread serving(s);
  std::vector<double> ms;
  std::vector<int> idle;
  for (int round = 0; round < 5; ++round) {
    for (int i = 0; i < 100; ++i) {
      const int fd = connect_idle(path);
      ASSERT_GE(fd, 0) << "connect " << i;
      idle.push_back(fd);
    }
    std::string answer;
    const auto t0 = std::chrono::steady_clock::now();
    const Status queried = query_status(path, false, answer);
    ASSERT_TRUE(queried.ok()) << queried.message();
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    EXPECT_EQ(answer, "answer\n");
  }
  serving.stop();
  std::sort(ms.begin(), ms.end());
  std::printf("answer behind 100 idle clients: median %.2f ms, max %.2f ms (5 rounds)\n", ms[2], ms.back());
  EXPECT_LE(ms[2], 100.0) << "median of 5 answers behind 100 idle clients, ms (max " << ms.back() << ")";
  EXPECT_EQ(s.served(), 5u);
  // Only kMaxClients slots: the other idle clients were dropped to make room, and counted.
  EXPECT_GE(s.dropped(), 500u - StatusServer::kMaxClients);
  EXPECT_LE(s.clients(), StatusServer::kMaxClients);
  for (const int fd : idle) close(fd);
}

// A client that sends half a request and waits is closed after kClientTime, unanswered.
TEST(StatusSocket, SlowClientIsClosedAfterItsTime) {
  const std::string path = temp_dir("status_slow") + "/status.sock";
  StatusServer s;
  ASSERT_TRUE(s.open(path).ok());
  ServingThread serving(s);
  const int fd = connect_idle(path);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(send(fd, "te", 2, MSG_NOSIGNAL), 2);
  timeval tv{5, 0};  // far longer than kClientTime: the server must close first
  setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  char buf[16];
  const auto t0 = std::chrono::steady_clock::now();
  const ssize_t n = recv(fd, buf, sizeof buf, 0);
  const double waited_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  close(fd);
  serving.stop();
  EXPECT_EQ(n, 0) << "closed without an answer";
  EXPECT_LT(waited_s, 4.0);
  EXPECT_EQ(s.served(), 0u);
  EXPECT_EQ(s.dropped(), 1u);
}
