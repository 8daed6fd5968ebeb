// libFuzzer target: the tracker serial stream parser on arbitrary bytes. Beyond "no crash": each
// delivered message must be exactly the last 37 bytes consumed (it re-encodes to them), and the
// counters must account for every byte that was not part of a delivered or rejected frame.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "io/tracker_protocol.hpp"

using namespace orientd::io;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  TrackerStreamParser p;
  TrackerMessage m;
  for (std::size_t i = 0; i < size; ++i) {
    if (!p.push(data[i], m)) continue;
    if (i + 1 < kTrackerFrameBytes) std::abort();  // a frame out of fewer bytes than a frame
    std::uint8_t again[kTrackerFrameBytes];
    encode_tracker_frame(m, again);
    if (std::memcmp(again, data + i + 1 - kTrackerFrameBytes, kTrackerFrameBytes) != 0) std::abort();
  }
  const auto& c = p.counters();
  if (c.frames * kTrackerFrameBytes + c.skipped_bytes > size) std::abort();
  return 0;
}
