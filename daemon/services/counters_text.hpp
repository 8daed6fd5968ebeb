// Counters as "name value" lines, for status and the end of a replay.
#pragma once

#include <string>

#include "pipeline/counters.hpp"

namespace orientd {
std::string format_counters(const EstimatorCounters& c);
}
