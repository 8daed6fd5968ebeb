// The status socket and the instance lock never touch what is not theirs: a file at the socket's
// path is refused, a live socket (another daemon's) is refused and survives, a dead one is
// replaced, and a server removes only the socket it bound. A second lock on the same path is
// refused with the holder's pid.
#include <gtest/gtest.h>

#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <thread>

#include "daemon/instance_lock.hpp"
#include "daemon/status_socket.hpp"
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
  const std::string e = s.open(path);
  EXPECT_NE(e.find("not a socket"), std::string::npos) << e;
  EXPECT_TRUE(std::filesystem::is_regular_file(path));
}

TEST(StatusSocket, LiveSocketIsRefusedAndSurvivesTheSecondServer) {
  const std::string path = temp_dir("status_live") + "/status.sock";
  StatusServer first;
  ASSERT_EQ(first.open(path), "");
  {
    StatusServer second;
    const std::string e = second.open(path);
    EXPECT_NE(e.find("another running orientd"), std::string::npos) << e;
  }
  EXPECT_TRUE(std::filesystem::is_socket(path));
  // The first still answers (the refused server's probe connection costs it one empty accept).
  std::string answer, why;
  std::atomic<bool> done{false};
  bool ok = false;
  std::thread client([&] {
    ok = query_status(path, false, answer, why);
    done.store(true);
  });
  while (!done.load()) {
    first.serve_one([](bool) { return std::string("first\n"); });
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
  ASSERT_EQ(a->open(path), "");
  // Someone else's socket replaces ours at the path: a's destructor must leave it.
  ASSERT_EQ(unlink(path.c_str()), 0);
  make_dead_socket(path);
  a.reset();
  EXPECT_TRUE(std::filesystem::is_socket(path));
}

TEST(InstanceLock, SecondHolderIsRefusedWithThePid) {
  const std::string path = temp_dir("instance_lock") + "/status.sock";
  InstanceLock first;
  ASSERT_EQ(first.take(path), "");
  InstanceLock second;
  const std::string e = second.take(path);
  EXPECT_NE(e.find("pid " + std::to_string(getpid())), std::string::npos) << e;
  // A symlink planted as the lock file is not followed.
  const std::string other = temp_dir("instance_lock_link") + "/x";
  { std::ofstream(other + ".target") << "precious\n"; }
  std::filesystem::create_symlink(other + ".target", other + ".lock");
  InstanceLock third;
  EXPECT_NE(third.take(other), "");
  EXPECT_EQ(first_line(other + ".target"), "precious");
}
