// Placing tracker results on the daemon's timeline: arrival minus the delivery delay, or the
// result's own time field on the flight computer's clock through the time sync (64-bit serial
// field, 56-bit CAN field taken at the nearest lap), plus the counted refusals: wrong tracker on
// a link, sequence gaps, no time sync yet, queue overflow.
#include "daemon/sources/tracker_intake.hpp"

#include <gtest/gtest.h>

#include "pipeline/contract.hpp"

namespace orientd {
namespace {

io::TrackerMessage msg(int id, std::uint8_t seq, std::uint64_t t_field_ns) {
  io::TrackerMessage m;
  m.tracker_id = static_cast<std::uint8_t>(id);
  m.sequence = seq;
  m.status = io::kTrackerStatusValid;
  m.t_exposure_tracker_ns = t_field_ns;
  return m;
}

struct IntakeTest : ::testing::Test {
  RuntimeCounters c;
  TimeSyncSlot sync;
  TrackerLinkConfig cfg{};
  void set_offset(std::int64_t fc_minus_daemon_ns) {
    sync.fc_minus_daemon_ns.store(fc_minus_daemon_ns);
    sync.synced.store(true);
  }
};

TEST_F(IntakeTest, ArrivalMinusDelay) {
  cfg.delivery_delay = Duration::from_ms(900);
  TrackerIntake in(cfg, sync, c);
  const Timestamp now = Timestamp::from_ns(50'000'000'000);
  in.accept(2, msg(2, 1, 123), 64, now);
  TrackerSample s;
  ASSERT_TRUE(in.take(s));
  EXPECT_EQ(s.tracker, 2);
  EXPECT_EQ(s.t_arrival, now);
  EXPECT_EQ((now - s.t_exposure).ns(), 900'000'000);
  EXPECT_TRUE(s.valid);
  EXPECT_FALSE(in.take(s));
}

TEST_F(IntakeTest, FcTimeThroughTheTimeSync) {
  cfg.time = TrackerTimeSource::kFcTime;
  TrackerIntake in(cfg, sync, c);
  const Timestamp now = Timestamp::from_ns(50'000'000'000);
  in.accept(1, msg(1, 1, 0), 64, now);  // before any time sync: cannot be placed
  TrackerSample s;
  EXPECT_FALSE(in.take(s));
  EXPECT_EQ(c.tracker_time_unsynced.load(), 1u);
  // The flight computer's clock is 3 days ahead of the daemon's.
  const std::int64_t offset = 3LL * 86400 * 1'000'000'000;
  set_offset(offset);
  const std::int64_t exposure_daemon = now.ns() - 1'234'567'890;
  in.accept(1, msg(1, 2, static_cast<std::uint64_t>(exposure_daemon + offset)), 64, now);
  ASSERT_TRUE(in.take(s));
  EXPECT_EQ(s.t_exposure.ns(), exposure_daemon);
  // The CAN field keeps 56 bits: the same instant, truncated, lands on the same time.
  const std::uint64_t full = static_cast<std::uint64_t>(exposure_daemon + offset) + (std::uint64_t{5} << 56);
  in.accept(1, msg(1, 3, full & ((std::uint64_t{1} << 56) - 1)), 56, now);
  ASSERT_TRUE(in.take(s));
  EXPECT_EQ(s.t_exposure.ns(), exposure_daemon);
}

TEST_F(IntakeTest, FcTimeAcrossTheFiftySixBitLap) {
  cfg.time = TrackerTimeSource::kFcTime;
  TrackerIntake in(cfg, sync, c);
  const std::uint64_t lap = std::uint64_t{1} << 56;
  // The flight computer's clock just past a lap; the exposure 1.5 s earlier, before the lap.
  const Timestamp now = Timestamp::from_ns(10'000'000'000);
  const std::int64_t offset = static_cast<std::int64_t>(lap) + 500'000'000 - now.ns();
  set_offset(offset);
  const std::uint64_t exposure_fc = lap - 1'000'000'000;  // field = lap - 1 s (mod lap)
  in.accept(2, msg(2, 1, exposure_fc & (lap - 1)), 56, now);
  TrackerSample s;
  ASSERT_TRUE(in.take(s));
  EXPECT_EQ(now.ns() - s.t_exposure.ns(), 1'500'000'000);
}

TEST_F(IntakeTest, RefusalsAreCounted) {
  TrackerIntake in(cfg, sync, c);
  const Timestamp now = Timestamp::from_ns(1'000'000'000);
  in.accept(1, msg(2, 1, 0), 64, now);  // tracker 2's result on tracker 1's link
  EXPECT_EQ(c.tracker_id_mismatch.load(), 1u);
  in.accept(1, msg(1, 1, 0), 64, now);
  in.accept(1, msg(1, 3, 0), 64, now);  // 2 is missing
  EXPECT_EQ(c.tracker_sequence_gaps.load(), 1u);
  for (std::uint8_t k = 4; k < 20; ++k) in.accept(1, msg(1, k, 0), 64, now);  // 18 queued, 8 fit
  EXPECT_EQ(c.tracker_link_overflow.load(), 10u);
  int taken = 0;
  TrackerSample s;
  while (in.take(s)) ++taken;
  EXPECT_EQ(taken, 8);
}

// The link's own tracker number and time width are the wiring's promise, not input (on in Debug
// and the sanitizer builds; death tests fork, so not under ThreadSanitizer).
#if ORIENTD_CONTRACTS_ACTIVE && !defined(__SANITIZE_THREAD__)
TEST_F(IntakeTest, ALinkOfNoTrackerIsABrokenContract) {
  TrackerIntake in(cfg, sync, c);
  const Timestamp now = Timestamp::from_ns(1'000'000'000);
  EXPECT_DEATH(in.accept(3, msg(3, 1, 0), 64, now), "contract broken.*tracker 1 or 2");
  EXPECT_DEATH(in.accept(1, msg(1, 1, 0), 65, now), "contract broken.*1-64 bits");
}
#endif

}  // namespace
}  // namespace orientd
