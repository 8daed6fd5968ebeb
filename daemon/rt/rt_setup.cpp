#include "daemon/rt/rt_setup.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/resource.h>

#include <cerrno>
#include <cstring>

namespace orientd {
namespace {

std::string errno_text(int e) { return std::string(std::strerror(e)); }

}  // namespace

Status pin_to_cpu(int cpu, const char* thread_name) {
  if (cpu < 0) return {};
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(static_cast<unsigned>(cpu), &set);
  if (const int e = pthread_setaffinity_np(pthread_self(), sizeof set, &set); e != 0)
    return Status::failure(std::string(thread_name) + ": cannot pin to CPU " + std::to_string(cpu) + " (" + errno_text(e) +
                           "); set threads." + thread_name + ".cpu to a CPU this machine has, or -1");
  return {};
}

// A ThreadSanitizer build runs every thread at SCHED_OTHER, whatever the config says. The TSan
// runtime takes internal spin locks inside instrumented atomics and thread exit; with SCHED_FIFO
// threads pinned to a shared CPU, a higher-priority thread spinning on such a lock never lets the
// lower-priority holder run, and the process livelocks (seen in the TSan live_cli_test: both CPUs
// at 100 %, no exit after SIGTERM; demoting the spinning threads with chrt released it at once).
// The daemon's own code takes no lock on a real-time thread; TSan builds are for finding races.
#if defined(__SANITIZE_THREAD__)
constexpr bool kRealTimePoliciesAllowed = false;
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
constexpr bool kRealTimePoliciesAllowed = false;
#else
constexpr bool kRealTimePoliciesAllowed = true;
#endif
#else
constexpr bool kRealTimePoliciesAllowed = true;
#endif

Status apply_thread_config(const ThreadConfig& t, const char* thread_name) {
  Status pin = pin_to_cpu(t.cpu, thread_name);
  if (!kRealTimePoliciesAllowed) return pin;
  int policy = SCHED_OTHER;
  if (t.policy == SchedPolicy::kFifo) policy = SCHED_FIFO;
  if (t.policy == SchedPolicy::kRr) policy = SCHED_RR;
  sched_param sp{};
  sp.sched_priority = t.policy == SchedPolicy::kOther ? 0 : t.priority;
  if (const int e = pthread_setschedparam(pthread_self(), policy, &sp); e != 0) {
    rlimit rl{};
    getrlimit(RLIMIT_RTPRIO, &rl);
    std::string msg = std::string(thread_name) + ": cannot set " + (policy == SCHED_FIFO ? "SCHED_FIFO" : "SCHED_RR") +
                      " priority " + std::to_string(t.priority) + " (" + errno_text(e) + "; RLIMIT_RTPRIO is " +
                      std::to_string(rl.rlim_cur) + "): run as root, or give the service LimitRTPRIO=" +
                      std::to_string(t.priority);
    if (!pin) msg += "; also " + pin.message();
    return Status::failure(msg);
  }
  return pin;
}

Status lock_all_memory() {
  if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
    const int e = errno;
    rlimit rl{};
    getrlimit(RLIMIT_MEMLOCK, &rl);
    return Status::failure("mlockall failed (" + errno_text(e) + "; RLIMIT_MEMLOCK is " + std::to_string(rl.rlim_cur) +
                           " bytes): run as root or give the service LimitMEMLOCK=infinity, or set threads.lock_memory = false");
  }
  return {};
}

void prefault_stack(std::size_t bytes) {
  // A volatile buffer the compiler cannot drop; writing each page commits it (and, after
  // mlockall, keeps it resident).
  constexpr std::size_t kMax = 512 * 1024;
  if (bytes > kMax) bytes = kMax;
  [[maybe_unused]] volatile unsigned char buf[kMax];
  for (std::size_t i = 0; i < bytes; i += 4096) buf[i] = 0;
}

void name_thread(const char* name) { pthread_setname_np(pthread_self(), name); }

}  // namespace orientd
