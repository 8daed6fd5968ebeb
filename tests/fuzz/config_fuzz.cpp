// libFuzzer target: the config loader on arbitrary bytes. Any input gives a config or a list of
// errors; none crashes, hangs or trips a sanitizer.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "config/orientd_config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const orientd::ConfigResult r = orientd::load_config_text(text, "fuzz.toml");
  if (r.ok()) (void)orientd::to_toml(r.config);  // a loaded config always writes back
  return 0;
}
