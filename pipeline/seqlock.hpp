// A latest-value slot for one writer and any number of readers (a seqlock).
//
// Contract:
//   - exactly one thread calls store(); any thread may call try_load()/load();
//   - T is trivially copyable (checked at compile time); the slot holds the newest value only
//     (overwrite-oldest is its overflow policy: a reader that is slow sees the newest state);
//   - store() never blocks or fails; try_load() returns false only when it overlapped a store, and
//     load() retries until it did not (a store is a few dozen word copies, so this is short).
// The payload is kept as atomic words, so the concurrent read of a half-written value is not a
// data race in the C++ model (and ThreadSanitizer agrees); the sequence number tells the reader to
// discard such a copy. Ordering without standalone fences (which GCC's ThreadSanitizer does not
// support): the writer stores the words with release after making the sequence odd, so a reader
// that acquires any word of a write in progress also sees the odd sequence when it re-reads it
// after its (acquire) word loads. On x86 these are plain loads and stores.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <cstring>
#include <type_traits>

namespace orientd {

template <class T>
class Seqlock {
  static_assert(std::is_trivially_copyable_v<T>, "Seqlock values are copied as bytes: T must be trivially copyable");

 public:
  Seqlock() { store(T{}); }
  Seqlock(const Seqlock&) = delete;
  Seqlock& operator=(const Seqlock&) = delete;

  void store(const T& v) noexcept {
    std::array<std::uint64_t, kWords> buf{};
    std::memcpy(buf.data(), &v, sizeof(T));
    const std::uint64_t s = seq_.load(std::memory_order_relaxed);
    seq_.store(s + 1, std::memory_order_relaxed);  // odd: a write is in progress
    for (std::size_t i = 0; i < kWords; ++i) words_[i].store(buf[i], std::memory_order_release);
    seq_.store(s + 2, std::memory_order_release);
  }

  [[nodiscard]] bool try_load(T& out) const noexcept {
    const std::uint64_t s1 = seq_.load(std::memory_order_acquire);
    if (s1 & 1u) return false;
    std::array<std::uint64_t, kWords> buf{};
    for (std::size_t i = 0; i < kWords; ++i) buf[i] = words_[i].load(std::memory_order_acquire);
    if (seq_.load(std::memory_order_relaxed) != s1) return false;
    std::memcpy(static_cast<void*>(&out), buf.data(), sizeof(T));
    return true;
  }

  T load() const noexcept {
    T v;
    while (!try_load(v)) {
    }
    return v;
  }

  // Number of completed stores (for tests and "has it changed" checks).
  std::uint64_t version() const noexcept { return seq_.load(std::memory_order_acquire) / 2; }

 private:
  static constexpr std::size_t kWords = (sizeof(T) + 7) / 8;
  std::atomic<std::uint64_t> seq_{0};
  std::array<std::atomic<std::uint64_t>, kWords> words_{};
};

}  // namespace orientd
