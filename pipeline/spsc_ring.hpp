// A lock-free single-producer / single-consumer ring of fixed, compile-time capacity.
//
// Contract:
//   - exactly one thread calls try_push (the producer) and exactly one thread calls front/pop/
//     try_pop (the consumer), for the ring's whole life; any other use is undefined;
//   - T is trivially copyable (checked at compile time): a slot is copied in and out, never
//     constructed or destroyed, so neither side allocates, locks or blocks;
//   - try_push on a full ring returns false and leaves the ring unchanged: the caller applies the
//     edge's overflow policy (drop-newest-and-count for samples) where it is wired;
//   - an element pushed is visible to the consumer once try_push returns (release/acquire).
// Layout (bench/ring_bench measures it against boost::lockfree::spsc_queue, docs/benchmarks.md):
// each shared index starts its own 128-byte group (x86 prefetches cache lines in adjacent
// pairs). The line after it holds that side's private state: its own index (so it never reads
// back the atomic it writes) and its cached copy of the other side's index (so it reads the other
// side's line only when the ring looks full, for the producer, or empty, for the consumer). With
// the private state on the shared index's own line instead, each side's private reads and writes
// contended with the other side spinning on that index: round trips fell to 0.85-0.92x boost's;
// with it in a group of its own, throughput fell to 0.96-1.04x.
// Spin hint: a try_push that finds the ring full and a front() that finds it empty, after
// re-reading the other side's index, execute one CPU spin-wait hint (x86 pause) before they
// return. A caller spinning on a full or empty ring otherwise re-reads the other side's index line
// as fast as the core can, and each re-read takes that line back from the side about to write it:
// the two sides then trade the line once per element. Without the hint, this layout measured at
// parity with boost in throughput (session medians 0.86-1.21x) and 1.12-1.39x in round trips; with
// it, 1.23x and 1.44x (scripts/bench-ring 5; docs/results.md has the latest run). A caller that
// drains the ring, as the daemon's threads do, pays one hint per drain.
#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <new>
#include <type_traits>

#include "pipeline/contract.hpp"
#include "pipeline/cpu_relax.hpp"

namespace orientd {

inline constexpr std::size_t kCacheLine = 64;
inline constexpr std::size_t kFalseSharingRange = 2 * kCacheLine;  // adjacent-line prefetch pairs

template <class T, std::size_t Capacity>
class SpscRing {
  static_assert(std::is_trivially_copyable_v<T>, "SpscRing elements are copied as bytes: T must be trivially copyable");
  static_assert(Capacity >= 2 && (Capacity & (Capacity - 1)) == 0, "Capacity must be a power of two");

 public:
  SpscRing() = default;
  SpscRing(const SpscRing&) = delete;
  SpscRing& operator=(const SpscRing&) = delete;

  static constexpr std::size_t capacity() { return Capacity; }

  // Producer. False when full (nothing written).
  [[nodiscard]] bool try_push(const T& v) noexcept {
    const std::size_t h = head_local_;
    if (h - tail_cache_ == Capacity) {
      tail_cache_ = tail_.load(std::memory_order_acquire);
      if (h - tail_cache_ == Capacity) return cpu_relax(), false;
    }
    slots_[h & kMask] = v;
    head_local_ = h + 1;
    head_.store(h + 1, std::memory_order_release);
    return true;
  }

  // Consumer. The oldest element, or nullptr when empty; valid until pop().
  [[nodiscard]] const T* front() noexcept {
    const std::size_t t = tail_local_;
    if (t == head_cache_) {
      head_cache_ = head_.load(std::memory_order_acquire);
      if (t == head_cache_) return cpu_relax(), nullptr;
    }
    return &slots_[t & kMask];
  }

  // Consumer. Removes the element front() returned; only after a non-null front().
  void pop() noexcept {
    ORIENTD_EXPECT(tail_local_ != head_cache_, "SpscRing::pop() on a ring that front() saw empty");
    const std::size_t t = tail_local_ + 1;
    tail_local_ = t;
    tail_.store(t, std::memory_order_release);
  }

  // Consumer. False when empty.
  [[nodiscard]] bool try_pop(T& out) noexcept {
    const T* p = front();
    if (!p) return false;
    out = *p;
    pop();
    return true;
  }

  // Either side; exact only when the other side is idle (for reports).
  std::size_t size_approx() const noexcept {
    return head_.load(std::memory_order_acquire) - tail_.load(std::memory_order_acquire);
  }

 private:
  static constexpr std::size_t kMask = Capacity - 1;

  alignas(kFalseSharingRange) std::atomic<std::size_t> head_{0};  // written by the producer
  alignas(kCacheLine) std::size_t head_local_ = 0;               // producer: its own index
  std::size_t tail_cache_ = 0;                                   // producer: its copy of tail_
  alignas(kFalseSharingRange) std::atomic<std::size_t> tail_{0};  // written by the consumer
  alignas(kCacheLine) std::size_t tail_local_ = 0;               // consumer: its own index
  std::size_t head_cache_ = 0;                                   // consumer: its copy of head_
  alignas(kFalseSharingRange) std::array<T, Capacity> slots_{};
};

}  // namespace orientd
