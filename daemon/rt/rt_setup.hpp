// Thin OS set-up for real-time threads. Each step returns whether it worked and, if not, one
// line saying what failed and what to do; the caller decides whether that refuses start-up
// (--require-rt) or is a warning (development machines).
#pragma once

#include <cstddef>
#include <string>

#include "config/orientd_config.hpp"
#include "pipeline/status.hpp"

namespace orientd {

// Policy, priority and CPU of the calling thread.
Status apply_thread_config(const ThreadConfig& t, const char* thread_name);
// Pins the calling thread to one CPU (-1: no change).
Status pin_to_cpu(int cpu, const char* thread_name);
// mlockall(MCL_CURRENT | MCL_FUTURE).
Status lock_all_memory();
// Touches `bytes` of the calling thread's stack so later growth never page-faults.
void prefault_stack(std::size_t bytes);
// Names the calling thread (shown by top -H, ps -L); up to 15 characters.
void name_thread(const char* name);

}  // namespace orientd
