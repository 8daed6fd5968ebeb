// The CAN sockets' re-open schedule (daemon/services/can_reopen.hpp): quick at first, doubling to 10 s
// while the interface stays broken, quick again once it has worked for a second.
#include "daemon/services/can_reopen.hpp"

#include <gtest/gtest.h>

using namespace orientd;

namespace {
Timestamp at_ms(std::int64_t ms) { return Timestamp{} + Duration::from_ms(1000000 + ms); }
}  // namespace

TEST(ReopenBackoff, AttemptsBackOffWhileFailuresGoOn) {
  ReopenBackoff b;
  EXPECT_FALSE(b.due(at_ms(0)));
  b.failed(at_ms(0));
  EXPECT_FALSE(b.due(at_ms(99)));
  EXPECT_TRUE(b.due(at_ms(100)));
  // Failures every 10 ms (each output cycle's write) do not move the scheduled attempt.
  b.failed(at_ms(50));
  EXPECT_TRUE(b.due(at_ms(100)));
  std::int64_t t = 100;
  std::vector<std::int64_t> delays;
  for (int i = 0; i < 10; ++i) {
    b.attempted();
    b.failed(at_ms(t));  // the new socket fails too
    const std::int64_t d = b.delay().ns() / 1000000;
    delays.push_back(d);
    EXPECT_FALSE(b.due(at_ms(t + d - 1)));
    EXPECT_TRUE(b.due(at_ms(t + d)));
    t += d;
  }
  EXPECT_EQ(delays, (std::vector<std::int64_t>{200, 400, 800, 1600, 3200, 6400, 10000, 10000, 10000, 10000}));
}

TEST(ReopenBackoff, QuickAgainAfterASecondWithoutFailure) {
  ReopenBackoff b;
  b.failed(at_ms(0));
  b.attempted();
  b.failed(at_ms(100));
  b.attempted();  // now 400 ms
  EXPECT_EQ(b.delay(), Duration::from_ms(400));
  b.maybe_settled(at_ms(900));  // 0.8 s since the last failure: not yet
  EXPECT_EQ(b.delay(), Duration::from_ms(400));
  b.maybe_settled(at_ms(1101));
  EXPECT_EQ(b.delay(), ReopenBackoff::kFirst);
  b.failed(at_ms(5000));
  EXPECT_TRUE(b.due(at_ms(5100)));
}

TEST(ReopenIfDue, TriesOnlyWhenDueAndCountsWhatCameOfIt) {
  ReopenBackoff b;
  std::atomic<std::uint64_t> reopens{0}, failures{0};
  int opens = 0;
  std::string result = "No such device";
  auto open = [&] { return ++opens, result.empty() ? Status() : Status::failure(result); };
  EXPECT_FALSE(reopen_if_due(b, at_ms(0), "test", reopens, failures, open));  // nothing failed
  EXPECT_EQ(opens, 0);
  b.failed(at_ms(0));
  EXPECT_FALSE(reopen_if_due(b, at_ms(99), "test", reopens, failures, open));  // not due yet
  EXPECT_EQ(opens, 0);
  EXPECT_FALSE(reopen_if_due(b, at_ms(100), "test", reopens, failures, open));  // due; the open fails
  EXPECT_EQ(opens, 1);
  EXPECT_EQ(failures.load(), 1u);
  EXPECT_TRUE(b.pending());  // a failed open schedules the next attempt, twice as far off
  EXPECT_FALSE(reopen_if_due(b, at_ms(299), "test", reopens, failures, open));
  EXPECT_EQ(opens, 1);
  result.clear();
  EXPECT_TRUE(reopen_if_due(b, at_ms(300), "test", reopens, failures, open));
  EXPECT_EQ(opens, 2);
  EXPECT_EQ(reopens.load(), 1u);
  EXPECT_EQ(failures.load(), 1u);
  EXPECT_FALSE(b.pending());
}
