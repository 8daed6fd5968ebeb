// `orientd can-decode FILE`: reads candump -L lines ("(time) iface ID#DATA"), assembles output
// sets by their counter and decodes them with the codec: how many sets were complete and valid,
// how many were damaged or incomplete, counter gaps, and the interval between sets. For
// integration tests on a real bus (vcan in tests/vm/) and for people with a capture.
#pragma once

#include <string>

namespace orientd {

int run_can_decode_command(const std::string& path, int base_id, bool fd, bool print_sets);

}  // namespace orientd
