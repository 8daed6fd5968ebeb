#include <cmath>
#include <cstdlib>

#include "daemon/cli/subcommands.hpp"

namespace orientd {

const CLI::Validator& seconds_check() {
  static const CLI::Validator v(
      [](std::string& text) -> std::string {
        char* end = nullptr;
        const double s = std::strtod(text.c_str(), &end);
        if (end == text.c_str() || *end != '\0' || !std::isfinite(s)) return "not a finite number of seconds: " + text;
        if (s < 0) return "negative: " + text;
        if (s != 0 && s < 1e-6) return "below 1 µs: " + text;
        return {};
      },
      "SECONDS");
  return v;
}

}  // namespace orientd
