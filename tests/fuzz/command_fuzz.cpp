// libFuzzer target: commands and time sync from the flight computer. The input is cut into
// 10-byte records (ID selector, length, 8 data bytes) that become frames; each goes through the
// decoder, the counter gate and the time unwrapper. Every accepted frame must re-encode to
// exactly itself, and a stale counter must never pass the gate twice in a row.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "io/command_codec.hpp"

using namespace orientd::io;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const InputCodecConfig cfg;
  CounterGate cmd_gate, sync_gate;
  FcTimeUnwrapper unwrap;
  for (std::size_t i = 0; i + 10 <= size; i += 10) {
    CanFrame f;
    static constexpr std::uint32_t kIds[4] = {0x190, 0x191, 0x180, 0x7FF};
    f.id = kIds[data[i] & 3];
    f.extended = (data[i] & 4) != 0;
    f.len = static_cast<std::uint8_t>(data[i + 1] % 9);
    std::memcpy(f.data.data(), data + i + 2, 8);
    const DecodedInput d = decode_input(f, cfg);
    if (d.verdict == InputVerdict::kCommand) {
      const CanFrame again = encode_command(d.command, cfg);
      if (again.id != f.id || again.len != 8 || std::memcmp(again.data.data(), f.data.data(), 8) != 0) std::abort();
      if (cmd_gate.accept(d.command.counter) && cmd_gate.accept(d.command.counter)) std::abort();
    } else if (d.verdict == InputVerdict::kTimeSync) {
      const CanFrame again = encode_time_sync(d.sync, cfg);
      if (std::memcmp(again.data.data(), f.data.data(), 8) != 0) std::abort();
      if (sync_gate.accept(d.sync.counter)) (void)unwrap.unwrap(d.sync.fc_time_us_mod);
    }
  }
  return 0;
}
