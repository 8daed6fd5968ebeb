// libFuzzer target: the persistent-state parser (a file on disk anyone may have damaged).
#include <cstddef>
#include <cstdint>
#include <string>

#include "daemon/services/state_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const orientd::EstimatorConfig cfg{};
  orientd::PersistentState s;
  std::string err;
  (void)orientd::decode_state(std::string_view(reinterpret_cast<const char*>(data), size), cfg, s);
  return 0;
}
