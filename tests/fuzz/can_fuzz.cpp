// libFuzzer target: can-utils text lines and the output-set decoder. Lines are split on '\n';
// every parsed frame goes into a six-frame window that the decoder must accept or refuse.
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

#include "io/can_frame.hpp"
#include "io/output_codec.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string_view text(reinterpret_cast<const char*>(data), size);
  std::vector<orientd::io::CanFrame> frames;
  while (!text.empty()) {
    const auto nl = text.find('\n');
    orientd::io::CanFrame f;
    if (orientd::io::parse_can_text(text.substr(0, nl), f)) {
      (void)orientd::io::to_can_text(f);
      frames.push_back(f);
      if (frames.size() > 6) frames.erase(frames.begin());
      (void)orientd::io::decode_output(frames, {0x180, false});
      (void)orientd::io::decode_output(std::span(frames).last(1), {0x180, true});
    }
    text = nl == std::string_view::npos ? std::string_view{} : text.substr(nl + 1);
  }
  return 0;
}
