// Time synchronisation and commands from the flight computer (io/command_codec.hpp), received on
// the supervisor thread: never on a real-time thread, so a flood at bus rate costs the real-time
// threads nothing. Accepted commands reach the output thread through ControlRing and are applied
// there between cycles (the estimator has one owner). Every frame is counted by verdict.
#pragma once

#include <string>

#include "config/orientd_config.hpp"
#include "daemon/services/can_reopen.hpp"
#include "daemon/rt/clock.hpp"
#include "daemon/rt/rings.hpp"
#include "daemon/rt/runtime_counters.hpp"
#include "io/can_bus_state.hpp"
#include "io/command_codec.hpp"
#include "io/socketcan.hpp"
#include "pipeline/status.hpp"

namespace orientd {

class CanInputs {
 public:
  CanInputs(const OrientdConfig& cfg, RuntimeCounters& counters, ControlRing& ring, TimeSyncSlot& sync);
  Status open();
  int fd() const { return rx_.fd(); }
  // Reads everything waiting (bounded per call) and handles it.
  void drain(Timestamp now);
  // Re-opens the socket, with back-off, after a read failed (daemon/services/can_reopen.hpp); fd() may
  // change. Call it every supervisor pass.
  void maintain(Timestamp now);
  // "time sync: ..." and the CAN bus state for the status, text or a JSON object (JSON: the
  // time sync object, then `, "can_bus": {...}`).
  std::string status(bool json, Timestamp now) const;
  // The controller state its last error frame reported (error-active until one says otherwise).
  io::CanBusState bus_state() const { return bus_state_; }

 private:
  void on_frame(const io::CanFrame& f, ReceiveTime rx);
  void on_error_frame(const io::CanFrame& f, std::uint32_t error_class, Timestamp now);
  bool own_id(std::uint32_t id) const;

  const OrientdConfig& cfg_;
  RuntimeCounters& c_;
  ControlRing& ring_;
  TimeSyncSlot& sync_slot_;
  io::CanReceiver rx_;
  io::InputCodecConfig codec_;
  io::CounterGate command_gate_, sync_gate_;
  io::FcTimeUnwrapper unwrap_;
  std::uint32_t kernel_drops_seen_ = 0;
  // The X/Y half of a set-Λ pair, waiting for its Z half with the next counter.
  bool lambda_xy_pending_ = false;
  std::uint8_t lambda_xy_counter_ = 0;
  std::int16_t lambda_x_ = 0, lambda_y_ = 0;
  Timestamp last_sync_;  // the offset itself lives in sync_slot_ (this thread writes it)
  io::CanBusState bus_state_ = io::CanBusState::kErrorActive;
  ReopenBackoff reopen_;
  Timestamp bus_state_since_;
};

}  // namespace orientd
