// The 1 Hz housekeeping set on CAN (io/housekeeping_codec.hpp): built on the housekeeping thread
// from the counters, the estimator snapshot, the tracker link state and health, and written on
// its own non-blocking socket, so the output thread's socket and timing are untouched. A refused
// frame is counted (hk_send_failures), never waited for.
#pragma once

#include <string>

#include "config/orientd_config.hpp"
#include "daemon/rt/rings.hpp"
#include "daemon/rt/runtime_counters.hpp"
#include "io/housekeeping_codec.hpp"
#include "daemon/services/can_reopen.hpp"
#include "io/socketcan.hpp"
#include "pipeline/calibration.hpp"

namespace orientd {

// The values of one housekeeping set, from what the housekeeping thread can see. Pure.
struct HousekeepingInputs {
  RuntimeCounterValues counters{};
  EstimatorSnapshot snapshot{};
  std::uint8_t health = 0;  // io::HealthBit
  Duration uptime;
  Timestamp now;
  std::int64_t tracker_last_arrival_ns[2] = {0, 0};
  bool tracker_last_valid[2] = {false, false};
};
io::HousekeepingValues housekeeping_values(const HousekeepingInputs& in, const CalibrationState& ground_cal,
                                           const Quat& ground_lambda);

class CanHousekeeping {
 public:
  CanHousekeeping(const CanConfig& cfg, RuntimeCounters& counters, const CalibrationState& ground_cal, const Quat& ground_lambda)
      : cfg_(cfg), c_(counters), ground_cal_(ground_cal), ground_lambda_(ground_lambda) {}
  Status open() { return sock_.open(cfg_.interface, cfg_.fd); }
  // Sends a set when one is due (every second from `first`).
  bool due(Timestamp now) const { return now >= next_; }
  void send(const HousekeepingInputs& in);
  // Re-opens the socket, with back-off, after a write failed (daemon/services/can_reopen.hpp).
  void maintain(Timestamp now);
  void start(Timestamp first) { next_ = first; }

 private:
  const CanConfig& cfg_;
  RuntimeCounters& c_;
  CalibrationState ground_cal_;
  Quat ground_lambda_;
  io::CanSocket sock_;
  ReopenBackoff reopen_;
  Timestamp next_;
  std::uint8_t counter_ = 0;
};

}  // namespace orientd
