// Contract checks: the calling code's side of an interface's promises (the SPSC ring's pop only
// after a non-null front; a tracker link passing its own tracker number). They guard the code,
// not the input: input is validated and counted in every build. Active in Debug and in the
// sanitizer builds (CMake defines ORIENTD_CONTRACTS with ORIENTD_SANITIZE), compiled out of
// Release, so the real-time paths pay nothing there. A broken contract aborts with its place.
#pragma once

#include <cstdio>
#include <cstdlib>

#if defined(ORIENTD_CONTRACTS) || !defined(NDEBUG)
#define ORIENTD_CONTRACTS_ACTIVE 1
#define ORIENTD_EXPECT(cond, what) ((cond) ? static_cast<void>(0) : ::orientd::contract_broken(#cond, what, __FILE__, __LINE__))
#else
#define ORIENTD_CONTRACTS_ACTIVE 0
#define ORIENTD_EXPECT(cond, what) static_cast<void>(0)
#endif

namespace orientd {

[[noreturn]] inline void contract_broken(const char* cond, const char* what, const char* file, int line) noexcept {
  std::fprintf(stderr, "orientd: contract broken at %s:%d: %s (%s)\n", file, line, what, cond);
  std::abort();
}

}  // namespace orientd
