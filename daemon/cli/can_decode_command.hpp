// `orientd can-decode FILE`: reads candump -L lines ("(time) iface ID#DATA"), assembles the
// daemon's output sets (and, given its base ID, the 1 Hz housekeeping sets) by their counter and
// decodes them with the codecs: how many sets were complete and valid, how many were damaged or
// incomplete, counter gaps, and the interval between sets. With a truth file (a recording's
// truth.csv on the daemon's clock) each output set is compared with the truth row nearest its
// time tag: per-axis attitude RMS and rate RMS. For integration tests on a real bus (vcan in
// tests/vm/) and for people with a capture.
#pragma once

#include <string>

namespace orientd {

struct CanDecodeOptions {
  std::string path;
  int base_id = 0x180;
  bool fd = false;
  bool print_sets = false;
  int housekeeping_base_id = -1;  // -1: housekeeping frames are "other IDs"
  std::string truth_path;         // compare with this truth.csv
  double fc_offset_s = 0;         // time tags flagged "flight computer's clock" minus this = daemon clock
  double skip_s = 0;              // leave the first seconds of sets out of the comparison
  double until_s = 1e30;          // ... and every set after this many seconds
  std::string dbc_path;           // also decode every valid set with this DBC and compare
};

int run_can_decode_command(const CanDecodeOptions& o);

}  // namespace orientd
