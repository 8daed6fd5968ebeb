// A reader for the subset of the DBC format that docs/orientd.dbc uses: messages (BO_) and their
// signals (SG_) in Intel byte order, signed or unsigned, with factor and offset, plain or
// multiplexed (M / mN). Enough to decode any frame of the file with the file's own numbers, so a
// capture can be checked against the published interface, not only against the codec. Pure.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "io/can_frame.hpp"
#include "pipeline/status.hpp"

namespace orientd::io {

struct DbcSignal {
  std::string name;
  unsigned start = 0, length = 0;
  bool is_signed = false;
  double factor = 1, offset = 0;
  bool multiplexor = false;  // "M"
  int mux = -1;              // "mN": present only when the message's multiplexor is N
};

struct DbcMessage {
  std::string name;
  std::vector<DbcSignal> signals;
};

using Dbc = std::map<std::uint32_t, DbcMessage>;

// Reads `path`; false with `why` ("file:line: what") on a signal line it cannot read, a byte
// order other than Intel, or a missing file.
Status load_dbc(const std::string& path, Dbc& out);

// The physical value of `s` in `f` (raw · factor + offset).
double decode_signal(const CanFrame& f, const DbcSignal& s);

// Every signal of `f` whose multiplexor value (if any) matches, by "MESSAGE.Signal"; nothing
// when the DBC has no message with f's ID.
void decode_frame(const Dbc& dbc, const CanFrame& f, std::map<std::string, double>& out);

}  // namespace orientd::io
