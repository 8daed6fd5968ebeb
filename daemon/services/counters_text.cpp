#include "daemon/services/counters_text.hpp"

#include <cstdio>

namespace orientd {

std::string format_counters(const EstimatorCounters& c) {
  std::string s;
  auto line = [&](const char* name, std::uint64_t v) {
    char b[96];
    std::snprintf(b, sizeof b, "  %-26s %llu\n", name, static_cast<unsigned long long>(v));
    s += b;
  };
#define ORIENTD_COUNTER_LINE(name) line(#name, c.name);
  ORIENTD_ESTIMATOR_COUNTERS(ORIENTD_COUNTER_LINE)
#undef ORIENTD_COUNTER_LINE
  return s;
}

}  // namespace orientd
