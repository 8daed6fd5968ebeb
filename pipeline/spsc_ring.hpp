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
// Layout: the producer's index and its cached copy of the consumer's index share one cache line,
// the consumer's pair another, so each side touches the other's line only when its cache says
// the ring looks full (producer) or empty (consumer). The groups sit 128 bytes apart, not 64: x86
// prefetches cache lines in adjacent pairs, and at 64 bytes the producer's and consumer's lines
// shared a pair. bench/ring_bench with the threads pinned to two CPUs of this shared VM measured
// 0.81-0.90x boost's throughput at 64 bytes (3 runs) and 0.90-1.23x at 128 (7 runs): run to run
// noise here is as large as the difference.
#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <new>
#include <type_traits>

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
    const std::size_t h = head_.load(std::memory_order_relaxed);
    if (h - tail_cache_ == Capacity) {
      tail_cache_ = tail_.load(std::memory_order_acquire);
      if (h - tail_cache_ == Capacity) return false;
    }
    slots_[h & kMask] = v;
    head_.store(h + 1, std::memory_order_release);
    return true;
  }

  // Consumer. The oldest element, or nullptr when empty; valid until pop().
  [[nodiscard]] const T* front() noexcept {
    const std::size_t t = tail_.load(std::memory_order_relaxed);
    if (t == head_cache_) {
      head_cache_ = head_.load(std::memory_order_acquire);
      if (t == head_cache_) return nullptr;
    }
    return &slots_[t & kMask];
  }

  // Consumer. Removes the element front() returned; only after a non-null front().
  void pop() noexcept { tail_.store(tail_.load(std::memory_order_relaxed) + 1, std::memory_order_release); }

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
  std::size_t tail_cache_ = 0;                              // producer's copy of tail_
  alignas(kFalseSharingRange) std::atomic<std::size_t> tail_{0};  // written by the consumer
  std::size_t head_cache_ = 0;                              // consumer's copy of head_
  alignas(kFalseSharingRange) std::array<T, Capacity> slots_{};
};

}  // namespace orientd
