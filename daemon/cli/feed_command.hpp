// `orientd feed-trackers`: the far side of the CAN bus for integration tests (tests/vm/): the
// flight computer's time sync and both star trackers. It asks a running daemon for its
// simulator's epoch (status "sim_epoch_ns"), rebuilds the same simulated world from the same
// config, and sends each tracker result in real time at its simulated arrival, as the four
// frames of io/tracker_can.hpp with the exposure on the flight computer's clock
// (tracker_link.time = "fc_time"), plus a time sync each second.
#pragma once

#include <string>

namespace orientd {

struct FeedOptions {
  std::string config_path;
  std::string status_socket;
  std::string interface = "vcan0";
  double fc_offset_s = 1000.0;  // the flight computer's clock minus CLOCK_MONOTONIC
  double duration_s = 0;        // 0: until the simulated results run out
};

int run_feed_trackers_command(const FeedOptions& o);

}  // namespace orientd
