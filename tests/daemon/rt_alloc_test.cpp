// Zero heap allocations on the real-time threads after start-up, over 62 s of live operation on
// the built-in simulated sensors. malloc/calloc/realloc/free and every operator new are
// interposed; each real-time thread marks itself through the runtime's loop-start hook, so only
// allocations made inside its loop are counted. Not built with sanitizers (they interpose the
// allocator themselves).
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <thread>

#include "daemon/cli/run_command.hpp"
#include "daemon/runtime/runtime.hpp"

extern "C" void* __libc_malloc(std::size_t);
extern "C" void* __libc_calloc(std::size_t, std::size_t);
extern "C" void* __libc_realloc(void*, std::size_t);
extern "C" void __libc_free(void*);

namespace {
thread_local bool t_in_rt_loop = false;
std::atomic<std::uint64_t> g_rt_allocations{0};
void note() {
  if (t_in_rt_loop) g_rt_allocations.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

extern "C" void* malloc(std::size_t n) {
  note();
  return __libc_malloc(n);
}
extern "C" void* calloc(std::size_t a, std::size_t b) {
  note();
  return __libc_calloc(a, b);
}
extern "C" void* realloc(void* p, std::size_t n) {
  note();
  return __libc_realloc(p, n);
}
extern "C" void free(void* p) { __libc_free(p); }

void* operator new(std::size_t n) {
  note();
  if (void* p = __libc_malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  note();
  return __libc_malloc(n ? n : 1);
}
void* operator new[](std::size_t n, const std::nothrow_t& t) noexcept { return operator new(n, t); }
void operator delete(void* p) noexcept { __libc_free(p); }
void operator delete[](void* p) noexcept { __libc_free(p); }
void operator delete(void* p, std::size_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::size_t) noexcept { __libc_free(p); }

using namespace orientd;

TEST(RtAllocations, TheCounterSeesAnAllocationOnAMarkedThread) {
  // The positive control: a marked thread that allocates is counted (so the real test can fail).
  const std::uint64_t before = g_rt_allocations.load();
  std::thread t([] {
    t_in_rt_loop = true;
    auto* v = new std::vector<int>(100);
    delete v;
    t_in_rt_loop = false;
  });
  t.join();
  EXPECT_GE(g_rt_allocations.load() - before, 2u);
}

namespace {

// 62 s of the built-in simulated sensors through the whole runtime with estimator `kind`.
void expect_no_allocations(const std::string& kind) {
  RuntimeOptions o;
  ASSERT_TRUE(load_run_config("", {"estimator.kind=" + kind}, 62.0, o.config));
  ASSERT_EQ(o.config.estimator.kind, kind);
  o.print_frames = false;
  o.print_status = false;
  o.config.status.enabled = false;  // no shared socket path between parallel tests
  o.record_dir = ::testing::TempDir() + "/rt_alloc_record";  // recording on: its rings are in the path too
  // Every kind of flight-computer command is applied on the output thread during the run.
  ControlCommand reset, lambda, only1, gyro, both;
  reset.kind = ControlCommand::kResetCalibration;
  lambda.kind = ControlCommand::kSetLambda;
  lambda.rotvec_rad[0] = 2e-5, lambda.rotvec_rad[2] = -1e-5;
  only1.kind = gyro.kind = both.kind = ControlCommand::kSelectMode;
  only1.mode = io::TrackerMode::kTracker1Only;
  gyro.mode = io::TrackerMode::kGyroOnly;
  both.mode = io::TrackerMode::kBoth;
  o.scripted_commands = {{Duration::from_s(25), reset}, {Duration::from_s(30), lambda}, {Duration::from_s(35), only1},
                         {Duration::from_s(40), gyro}, {Duration::from_s(45), both}};
  std::atomic<int> marked{0};
  o.on_rt_loop_start = [&] {
    t_in_rt_loop = true;
    marked.fetch_add(1);
  };
  g_rt_allocations.store(0);
  Runtime rt(std::move(o));
  const RunResult r = rt.run();
  ASSERT_EQ(r.exit_code, 0);
  EXPECT_EQ(marked.load(), 3);  // acquisition, trackers, output
  EXPECT_GE(r.counters.gyro_edges, 62u * 700u - 10u);
  EXPECT_GE(r.counters.output_cycles, 620u);
  EXPECT_EQ(r.counters.commands_applied, 5u);  // reset, Λ, three modes: each applied
  EXPECT_EQ(r.counters.commands_refused, 0u);
  EXPECT_GE(r.counters.tracker_mode_dropped, 8u);  // tracker 2 for 5 s, both for 5 s
  EXPECT_EQ(g_rt_allocations.load(), 0u) << "heap allocations inside real-time loops (estimator " << kind << ")";
}

}  // namespace

TEST(RtAllocations, NoneInRealTimeThreadsOver60SecondsOfOperation) { expect_no_allocations("joint"); }

TEST(RtAllocations, NoneWithTheKalmanEstimator) { expect_no_allocations("kalman"); }
