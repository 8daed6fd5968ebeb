// SpscRing against boost::lockfree::spsc_queue, in the same run and binary, same element and
// capacity: throughput (one producer and one consumer thread streaming 1 M items) and round-trip
// latency (ping-pong of one item through two rings). Run: build/release/bench/ring_bench
// The two threads are pinned to CPUs 0 and 1: left to the scheduler they sometimes share one CPU,
// and the figures then swing by a factor of five between runs on this 2-core machine.
#include <benchmark/benchmark.h>

#include <pthread.h>
#include <sched.h>

#include <boost/lockfree/spsc_queue.hpp>
#include <cstdint>
#include <memory>
#include <thread>

#include "pipeline/spsc_ring.hpp"

namespace {

constexpr std::size_t kCapacity = 1024;

// Pins the calling thread to `cpu` when the machine has it (a one-CPU machine runs unpinned).
void pin(int cpu) {
  if (cpu >= static_cast<int>(std::thread::hardware_concurrency())) return;
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  pthread_setaffinity_np(pthread_self(), sizeof set, &set);
}

// The benchmark's own thread (producer) on CPU 0 for the whole run, restored afterwards.
struct PinMain {
  cpu_set_t old;
  PinMain() {
    pthread_getaffinity_np(pthread_self(), sizeof old, &old);
    pin(0);
  }
  ~PinMain() { pthread_setaffinity_np(pthread_self(), sizeof old, &old); }
};
constexpr std::int64_t kItems = 1'000'000;

struct Sample {  // the size of a gyro ring entry
  std::int64_t t_ns;
  double u[3];
  std::int64_t pushed_ns;
};

struct Ours {
  orientd::SpscRing<Sample, kCapacity> q;
  bool push(const Sample& s) { return q.try_push(s); }
  bool pop(Sample& s) { return q.try_pop(s); }
};
struct Boost {
  boost::lockfree::spsc_queue<Sample, boost::lockfree::capacity<kCapacity>> q;
  bool push(const Sample& s) { return q.push(s); }
  bool pop(Sample& s) { return q.pop(s); }
};

template <class Q>
void throughput(benchmark::State& state) {
  const PinMain pinned;
  for (auto _ : state) {
    auto q = std::make_unique<Q>();
    std::thread consumer([&] {
      pin(1);
      Sample s{};
      std::int64_t sum = 0;
      for (std::int64_t n = 0; n < kItems;)
        if (q->pop(s)) sum += s.t_ns, ++n;
      benchmark::DoNotOptimize(sum);
    });
    Sample s{};
    for (std::int64_t i = 0; i < kItems;) {
      s.t_ns = i;
      if (q->push(s)) ++i;
    }
    consumer.join();
  }
  state.SetItemsProcessed(state.iterations() * kItems);
}

template <class Q>
void round_trip(benchmark::State& state) {
  constexpr std::int64_t kTrips = 100'000;
  const PinMain pinned;
  for (auto _ : state) {
    auto ping = std::make_unique<Q>();
    auto pong = std::make_unique<Q>();
    std::thread echo([&] {
      pin(1);
      Sample s{};
      for (std::int64_t n = 0; n < kTrips; ++n) {
        while (!ping->pop(s)) {
        }
        while (!pong->push(s)) {
        }
      }
    });
    Sample s{};
    for (std::int64_t n = 0; n < kTrips; ++n) {
      s.t_ns = n;
      while (!ping->push(s)) {
      }
      while (!pong->pop(s)) {
      }
    }
    echo.join();
  }
  state.SetItemsProcessed(state.iterations() * kTrips);  // items/s = round trips per second
}

BENCHMARK(throughput<Ours>)->Name("throughput/orientd::SpscRing")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(throughput<Boost>)->Name("throughput/boost::spsc_queue")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(round_trip<Ours>)->Name("round_trip/orientd::SpscRing")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(round_trip<Boost>)->Name("round_trip/boost::spsc_queue")->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
