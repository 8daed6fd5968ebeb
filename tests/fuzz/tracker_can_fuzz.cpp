// libFuzzer target: the tracker CAN link. The input is cut into 10-byte records (ID selector,
// length, 8 data bytes) that become frames on the two trackers' IDs (and a few others); each
// goes to both assemblers. Every result must carry tracker id 1|2 and re-encode to four frames
// that a fresh assembler turns back into the same result.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "io/tracker_can.hpp"

using namespace orientd::io;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  TrackerCanAssembler a[2] = {TrackerCanAssembler(0x1A0), TrackerCanAssembler(0x1A4)};
  for (std::size_t i = 0; i + 10 <= size; i += 10) {
    CanFrame f;
    f.id = 0x19E + (data[i] & 0x0F);  // 0x19E .. 0x1AD: both trackers' IDs and their neighbours
    f.extended = (data[i] & 0x10) != 0;
    f.fd = (data[i] & 0x20) != 0;
    f.len = static_cast<std::uint8_t>(data[i + 1] % 9);
    std::memcpy(f.data.data(), data + i + 2, 8);
    for (int t = 0; t < 2; ++t) {
      TrackerMessage m;
      if (!a[t].push(f, m)) continue;
      if (m.tracker_id != 1 && m.tracker_id != 2) std::abort();
      TrackerCanAssembler check(t == 0 ? 0x1A0 : 0x1A4);
      TrackerMessage again;
      int results = 0;
      for (const CanFrame& g : encode_tracker_can(m, t == 0 ? 0x1A0 : 0x1A4)) results += check.push(g, again) ? 1 : 0;
      if (results != 1 || again.sequence != m.sequence || again.t_exposure_tracker_ns != m.t_exposure_tracker_ns ||
          again.status != m.status || again.stars != m.stars || std::memcmp(again.q.data(), m.q.data(), sizeof m.q) != 0)
        std::abort();
    }
  }
  return 0;
}
