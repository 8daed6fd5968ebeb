// The serial tracker link end to end over pseudo-terminal pairs (the kernel's tty layer in raw
// mode, as a UART would be): frames split across writes, noise, a corrupted frame, a frame with
// the wrong tracker id, a sequence gap, and a hang-up, each delivered or counted as it should be.
#include "daemon/sources/serial_trackers.hpp"

#include <fcntl.h>
#include <poll.h>
#include <stdlib.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "daemon/rt/clock.hpp"

namespace orientd {
namespace {

struct Pty {
  int master = -1;
  std::string slave;
  Pty() {
    master = posix_openpt(O_RDWR | O_NOCTTY);
    if (master >= 0 && grantpt(master) == 0 && unlockpt(master) == 0) slave = ptsname(master);
  }
  ~Pty() { close_master(); }
  void close_master() {
    if (master >= 0) ::close(master);
    master = -1;
  }
  void write_bytes(const std::vector<std::uint8_t>& b) const { ASSERT_EQ(::write(master, b.data(), b.size()), static_cast<ssize_t>(b.size())); }
};

std::vector<std::uint8_t> frame(std::uint8_t id, std::uint8_t seq, bool valid = true) {
  io::TrackerMessage m;
  m.tracker_id = id;
  m.sequence = seq;
  m.status = valid ? io::kTrackerStatusValid : 0;
  m.q = {0.5, 0.5, -0.5, 0.5};
  std::vector<std::uint8_t> f(io::kTrackerFrameBytes);
  io::encode_tracker_frame(m, f.data());
  return f;
}

// Polls the source's descriptors like the tracker thread and takes everything within `ms`.
std::vector<TrackerSample> collect(SerialTrackerSource& src, int ms, std::size_t want) {
  std::vector<TrackerSample> out;
  const Timestamp end = monotonic_now() + Duration::from_ms(ms);
  while (monotonic_now() < end && out.size() < want) {
    int fds[TrackerSource::kMaxFds];
    const int n = src.fds(fds, TrackerSource::kMaxFds);
    pollfd p[TrackerSource::kMaxFds];
    for (int i = 0; i < n; ++i) p[i] = {fds[i], POLLIN, 0};
    poll(p, static_cast<nfds_t>(n), 20);
    TrackerSample s;
    while (src.take(monotonic_now(), s)) out.push_back(s);
  }
  return out;
}

class SerialTrackers : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_FALSE(t1.slave.empty());
    ASSERT_FALSE(t2.slave.empty());
    ASSERT_TRUE(p1.open(t1.slave, 460800).ok());
    ASSERT_TRUE(p2.open(t2.slave, 460800).ok());
  }
  Pty t1, t2;
  io::SerialPort p1, p2;
  RuntimeCounters c;
  TrackerLinkConfig link{};  // time = "arrival", delivery_delay_s = 1
  TimeSyncSlot sync;
  TrackerIntake intake{link, sync, c};
};

TEST_F(SerialTrackers, FramesFromBothLinesWithExposureFromArrival) {
  io::SerialPort* ports[2] = {&p1, &p2};
  SerialTrackerSource src(ports, intake, c);
  const auto f1 = frame(1, 10), f2 = frame(2, 20, false);
  t1.write_bytes(std::vector<std::uint8_t>(f1.begin(), f1.begin() + 11));  // split across writes
  t2.write_bytes(f2);
  usleep(20000);
  t1.write_bytes(std::vector<std::uint8_t>(f1.begin() + 11, f1.end()));
  const auto got = collect(src, 2000, 2);
  ASSERT_EQ(got.size(), 2u);
  for (const auto& s : got) {
    EXPECT_EQ((s.t_arrival - s.t_exposure).ns(), 1000000000);
    EXPECT_NEAR(s.q_inertial_from_st.w(), 0.5, 1e-9);
    EXPECT_NEAR(s.q_inertial_from_st.z(), 0.5, 1e-9);
    EXPECT_EQ(s.valid, s.tracker == 1);  // tracker 2's frame had its valid bit clear
  }
  EXPECT_EQ(c.tracker_bytes.load(), 2 * io::kTrackerFrameBytes);
  EXPECT_EQ(c.tracker_bytes_skipped.load(), 0u);
}

TEST_F(SerialTrackers, HostileBytesAreCountedAndTheLinkRecovers) {
  io::SerialPort* ports[2] = {&p1, &p2};
  SerialTrackerSource src(ports, intake, c);
  std::vector<std::uint8_t> s = {0x00, 0xA5, 0x13, 0x37};           // noise
  auto bad = frame(1, 1);
  bad[15] ^= 0xFF;                                                      // CRC fails
  s.insert(s.end(), bad.begin(), bad.end());
  const auto other = frame(2, 2);                                       // tracker 2's frame on line 1
  s.insert(s.end(), other.begin(), other.end());
  const auto g3 = frame(1, 3), g5 = frame(1, 5);                        // 4 is missing
  s.insert(s.end(), g3.begin(), g3.end());
  s.insert(s.end(), g5.begin(), g5.end());
  t1.write_bytes(s);
  const auto got = collect(src, 2000, 2);
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(c.tracker_bad_frames.load(), 1u);
  EXPECT_EQ(c.tracker_id_mismatch.load(), 1u);
  EXPECT_EQ(c.tracker_sequence_gaps.load(), 1u);
  EXPECT_GE(c.tracker_bytes_skipped.load(), 4u);
}

TEST_F(SerialTrackers, AHangUpIsOneCountedErrorAndTheOtherLineCarriesOn) {
  io::SerialPort* ports[2] = {&p1, &p2};
  SerialTrackerSource src(ports, intake, c);
  t1.close_master();  // the far end goes away: reads on the slave now fail with EIO
  int fds[TrackerSource::kMaxFds];
  ASSERT_EQ(src.fds(fds, TrackerSource::kMaxFds), 2);
  t2.write_bytes(frame(2, 1));
  const auto got = collect(src, 2000, 1);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].tracker, 2);
  (void)collect(src, 100, 99);
  EXPECT_EQ(c.tracker_link_errors.load(), 1u);
  EXPECT_EQ(src.fds(fds, TrackerSource::kMaxFds), 1);  // the dead line left the poll set
}

TEST(SerialPortOpen, ClearErrors) {
  io::SerialPort p;
  EXPECT_EQ(p.open("/dev/orientd-no-such-tty", 115200).message(), "cannot open /dev/orientd-no-such-tty: No such file or directory");
  io::SerialPort q;
  EXPECT_EQ(q.open("/dev/null", 115200).message().rfind("/dev/null is not a serial line", 0), 0u);
  io::SerialPort r;
  EXPECT_EQ(r.open("/dev/null", 12345).message(), "/dev/null: unsupported speed 12345");
}

}  // namespace
}  // namespace orientd
