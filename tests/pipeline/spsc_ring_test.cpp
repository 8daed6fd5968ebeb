// The SPSC ring and the seqlock: semantics on one thread, then two-thread stress runs that the
// `tsan` preset checks for data races (and every preset checks for loss, duplication, order).
#include <gtest/gtest.h>

#include <atomic>
#include <cstdint>
#include <thread>

#include "pipeline/seqlock.hpp"
#include "pipeline/spsc_ring.hpp"

using namespace orientd;

TEST(SpscRing, FifoFullAndEmpty) {
  SpscRing<int, 4> r;
  int v = 0;
  EXPECT_FALSE(r.try_pop(v));
  EXPECT_EQ(r.front(), nullptr);
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(r.try_push(i));
  EXPECT_FALSE(r.try_push(99));  // full: refused, nothing overwritten
  EXPECT_EQ(r.size_approx(), 4u);
  for (int i = 0; i < 4; ++i) {
    ASSERT_NE(r.front(), nullptr);
    EXPECT_EQ(*r.front(), i);
    r.pop();
  }
  EXPECT_FALSE(r.try_pop(v));
}

// The contract checks (pipeline/contract.hpp) are on in Debug and the sanitizer builds, off in
// Release; death tests fork, which ThreadSanitizer does not follow well, so not under it.
#if ORIENTD_CONTRACTS_ACTIVE && !defined(__SANITIZE_THREAD__)
TEST(SpscRingDeathTest, PopWithoutAnElementIsABrokenContract) {
  SpscRing<int, 4> r;
  EXPECT_DEATH(r.pop(), "contract broken.*front\\(\\) saw empty");
  ASSERT_TRUE(r.try_push(1));
  ASSERT_NE(r.front(), nullptr);
  r.pop();
  EXPECT_DEATH(r.pop(), "contract broken");
}
#endif

TEST(SpscRing, WrapsAroundManyTimes) {
  SpscRing<std::uint64_t, 8> r;
  std::uint64_t next_in = 0, next_out = 0;
  for (int round = 0; round < 1000; ++round) {
    const int n = 1 + round % 8;
    for (int i = 0; i < n; ++i) ASSERT_TRUE(r.try_push(next_in++));
    std::uint64_t v = 0;
    for (int i = 0; i < n; ++i) {
      ASSERT_TRUE(r.try_pop(v));
      ASSERT_EQ(v, next_out++);
    }
  }
}

struct Item {
  std::uint64_t seq;
  std::uint64_t check;  // a function of seq: a torn or stale slot shows here
};

TEST(SpscRing, TwoThreadStressNoLossNoDuplicateInOrder) {
  constexpr std::uint64_t kN = 2'000'000;
  auto ring = std::make_unique<SpscRing<Item, 256>>();
  std::uint64_t refused = 0;
  std::thread producer([&] {
    for (std::uint64_t i = 0; i < kN;) {
      if (ring->try_push({i, i * 0x9E3779B97F4A7C15ull})) ++i;
      else ++refused;
    }
  });
  std::uint64_t expect = 0, bad = 0;
  while (expect < kN) {
    Item it{};
    if (!ring->try_pop(it)) continue;
    if (it.seq != expect || it.check != it.seq * 0x9E3779B97F4A7C15ull) ++bad;
    expect = it.seq + 1;
  }
  producer.join();
  EXPECT_EQ(bad, 0u);
  EXPECT_EQ(ring->size_approx(), 0u);
  RecordProperty("refused_pushes", std::to_string(refused));
}

struct Snapshot {
  std::uint64_t a, b, c, d, e;  // all equal in every stored value
};

TEST(Seqlock, ReadersNeverSeeATornValue) {
  Seqlock<Snapshot> slot;
  constexpr std::uint64_t kWrites = 500'000;
  std::atomic<bool> done{false};
  std::atomic<bool> reader_started{false};
  std::thread writer([&] {
    // On a loaded machine the writer can finish all its stores before the reader runs once
    // (reads would be 0 and the test prove nothing): wait for the reader to be running.
    while (!reader_started.load(std::memory_order_acquire)) std::this_thread::yield();
    for (std::uint64_t k = 1; k <= kWrites; ++k) slot.store({k, k, k, k, k});
    done.store(true, std::memory_order_release);
  });
  std::uint64_t torn = 0, backwards = 0, last = 0, reads = 0;
  reader_started.store(true, std::memory_order_release);
  while (!done.load(std::memory_order_acquire)) {
    const Snapshot s = slot.load();
    ++reads;
    if (s.a != s.b || s.b != s.c || s.c != s.d || s.d != s.e) ++torn;
    if (s.a < last) ++backwards;
    last = s.a;
  }
  writer.join();
  EXPECT_EQ(torn, 0u);
  EXPECT_EQ(backwards, 0u);
  EXPECT_EQ(slot.load().a, kWrites);
  EXPECT_GT(reads, 0u);
}

TEST(Seqlock, TryLoadRefusesNothingWhenIdle) {
  Seqlock<Snapshot> slot;
  slot.store({7, 7, 7, 7, 7});
  Snapshot s{};
  EXPECT_TRUE(slot.try_load(s));
  EXPECT_EQ(s.e, 7u);
  EXPECT_EQ(slot.version(), 2u);  // the constructor's store and this one
}
