// Test stimulus for tests/vm/gpio_trigger_test.sh: drives a gpio-sim line with a square wave
// through its sysfs "pull" attribute, one rising edge per period on absolute CLOCK_MONOTONIC
// deadlines, for SECONDS of wall time, and reports how many rising edges it made, how many periods
// it woke late for and how many it skipped. A period woken more than one period late is not made
// up with edges back to back: under emulation the guest's one CPU is sometimes slower than 700 Hz
// of edges, and a stimulus above every normal thread that catches up would then run without pause
// and starve the daemon's housekeeping, the status client and the tracker feed (seen as status
// answers missing and the feed starting 20 s late). It starts again from now instead.
//   gpio_stimulus PULL_PATH RATE_HZ SECONDS
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

static void add_ns(struct timespec* t, long long ns) {
  long long v = (long long)t->tv_nsec + ns;
  t->tv_sec += (time_t)(v / 1000000000LL);
  t->tv_nsec = (long)(v % 1000000000LL);
}

static long long ns_of(const struct timespec* t) { return (long long)t->tv_sec * 1000000000LL + t->tv_nsec; }

static int put(int fd, const char* s) { return pwrite(fd, s, strlen(s), 0) == (ssize_t)strlen(s) ? 0 : -1; }

int main(int argc, char** argv) {
  if (argc != 4) return fprintf(stderr, "usage: %s PULL_PATH RATE_HZ SECONDS\n", argv[0]), 2;
  const double rate = atof(argv[2]), secs = atof(argv[3]);
  if (rate <= 0 || secs <= 0) return fprintf(stderr, "gpio_stimulus: bad rate or duration\n"), 2;
  const int fd = open(argv[1], O_WRONLY);
  if (fd < 0) return fprintf(stderr, "gpio_stimulus: %s: %s\n", argv[1], strerror(errno)), 1;
  const long long period = (long long)(1e9 / rate + 0.5);
  if (put(fd, "pull-down") != 0) return fprintf(stderr, "gpio_stimulus: write: %s\n", strerror(errno)), 1;
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  const long long end_ns = ns_of(&t) + (long long)(secs * 1e9);
  add_ns(&t, period);
  long long edges = 0, late = 0, skipped = 0;
  while (ns_of(&t) < end_ns) {
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &t, NULL);
    struct timespec now;
    clock_gettime(CLOCK_MONOTONIC, &now);
    const long long behind = ns_of(&now) - ns_of(&t);
    if (behind > period / 2) ++late;
    if (behind > period) {  // re-anchor on now: the missed periods are skipped, not made up
      skipped += behind / period;
      t = now;
    }
    if (put(fd, "pull-up") != 0) return fprintf(stderr, "gpio_stimulus: write: %s\n", strerror(errno)), 1;
    ++edges;
    struct timespec half = t;
    add_ns(&half, period / 2);
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &half, NULL);
    if (put(fd, "pull-down") != 0) return fprintf(stderr, "gpio_stimulus: write: %s\n", strerror(errno)), 1;
    add_ns(&t, period);
  }
  printf("gpio_stimulus: %lld rising edges at %.0f Hz, %lld periods woken over half a period late, %lld skipped\n", edges, rate,
         late, skipped);
  return 0;
}
