#include "daemon/services/can_inputs.hpp"

#include <linux/can/error.h>

#include <cmath>
#include <cstdio>

#include "daemon/sources/can_drain.hpp"
#include "pipeline/quat.hpp"

namespace orientd {

CanInputs::CanInputs(const OrientdConfig& cfg, RuntimeCounters& counters, ControlRing& ring, TimeSyncSlot& sync)
    : cfg_(cfg), c_(counters), ring_(ring), sync_slot_(sync) {
  codec_.command_id = static_cast<std::uint32_t>(cfg.can.command_id);
  codec_.time_sync_id = static_cast<std::uint32_t>(cfg.can.time_sync_id);
}

Status CanInputs::open() { return rx_.open(cfg_.can.interface); }

bool CanInputs::own_id(std::uint32_t id) const {
  auto in = [id](int base, int count) { return id >= static_cast<std::uint32_t>(base) && id < static_cast<std::uint32_t>(base + count); };
  return in(cfg_.can.output_base_id, cfg_.can.output_frames()) ||
         (cfg_.can.housekeeping && in(cfg_.can.housekeeping_base_id, cfg_.can.housekeeping_frames()));
}

void CanInputs::drain(Timestamp now) {
  // Bounded: the supervisor still reports during a flood. A time sync is placed at the frame's
  // kernel receive time: this (not real-time) thread may read it milliseconds later, and that
  // delay would go straight into every time tag.
  const CanDrain d = drain_can(
      rx_, kernel_drops_seen_, 4096, now, [&](const io::CanFrame& f, ReceiveTime rx) { on_frame(f, rx); },
      [&](const io::CanFrame& f, std::uint32_t err) { on_error_frame(f, err, now); });
  if (d.read_error) {
    bump(c_.can_rx_errors);
    reopen_.failed(now);
  }
  if (d.new_kernel_drops != 0) bump(c_.can_rx_overflow, d.new_kernel_drops);
}

void CanInputs::on_error_frame(const io::CanFrame& f, std::uint32_t err, Timestamp now) {
  bump(c_.can_error_frames);
  if (err & CAN_ERR_BUSOFF) bump(c_.can_bus_off);
  if (const auto s = io::bus_state_from_error_frame(err, f.data[1]); s && *s != bus_state_) {
    if (*s == io::CanBusState::kErrorPassive) bump(c_.can_error_passive);
    std::fprintf(stderr, "orientd: CAN %s: controller %s (was %s)\n", cfg_.can.interface.c_str(), io::to_string(*s),
                 io::to_string(bus_state_));
    bus_state_ = *s;
    bus_state_since_ = now;
  }
}

void CanInputs::maintain(Timestamp now) {
  reopen_.maybe_settled(now);
  if (reopen_if_due(reopen_, now, "CAN inputs", c_.can_reopens, c_.can_reopen_failures,
                    [&] { return rx_.open(cfg_.can.interface); }))
    kernel_drops_seen_ = 0;  // a new socket counts its drops from zero
}

void CanInputs::on_frame(const io::CanFrame& f, ReceiveTime rx) {
  if (!f.extended && own_id(f.id)) return;  // our own output and housekeeping sets, looped back by the kernel
  bump(c_.can_rx_frames);
  const io::DecodedInput d = io::decode_input(f, codec_);
  switch (d.verdict) {
    case io::InputVerdict::kOtherId: bump(c_.can_rx_other_ids); return;
    case io::InputVerdict::kBadLength:
    case io::InputVerdict::kBadCrc:
    case io::InputVerdict::kBadContent: bump(c_.can_rx_bad_frames); return;
    case io::InputVerdict::kTimeSync: {
      if (!sync_gate_.accept(d.sync.counter)) return bump(c_.can_rx_stale_counter);
      bump(c_.time_syncs);
      // Without a usable kernel receive time the sync is not applied: placed at its read time it
      // would shift the offset, and every tracker exposure mapped through it, by the read's
      // delay (a starved supervisor on the emulated PREEMPT_RT board read one 1.2 s late, and the
      // attitude went 335″ off at the orbital rate). The previous offset stays; the flight
      // computer's clock does not drift measurably between syncs.
      if (!rx.kernel) return bump(c_.time_sync_untimed);
      const std::uint64_t fc_us = unwrap_.unwrap(d.sync.fc_time_us_mod);
      last_sync_ = rx.t;
      // The offset first, then the flag (release): the output thread never uses a stale offset
      // with a fresh flag.
      sync_slot_.fc_minus_daemon_ns.store(static_cast<std::int64_t>(fc_us) * 1000 - rx.t.ns(), std::memory_order_relaxed);
      sync_slot_.synced.store(true, std::memory_order_release);
      return;
    }
    case io::InputVerdict::kCommand: break;
  }
  if (!command_gate_.accept(d.command.counter)) return bump(c_.can_rx_stale_counter);
  bump(c_.commands_accepted);
  ControlCommand cmd;
  switch (d.command.code) {
    case io::CommandCode::kResetCalibration: cmd.kind = ControlCommand::kResetCalibration; break;
    case io::CommandCode::kSelectMode:
      cmd.kind = ControlCommand::kSelectMode;
      cmd.mode = d.command.mode;
      break;
    case io::CommandCode::kLambdaXY:
      lambda_xy_pending_ = true;
      lambda_xy_counter_ = d.command.counter;
      lambda_x_ = d.command.arg[0];
      lambda_y_ = d.command.arg[1];
      return;
    case io::CommandCode::kLambdaZApply:
      if (!lambda_xy_pending_ || d.command.counter != static_cast<std::uint8_t>(lambda_xy_counter_ + 1)) {
        bump(c_.command_sequence_errors);  // a Z half without its X/Y half just before it
        lambda_xy_pending_ = false;
        return;
      }
      lambda_xy_pending_ = false;
      cmd.kind = ControlCommand::kSetLambda;
      cmd.rotvec_rad[0] = lambda_x_ * io::kLambdaLsbArcsec * kRadPerArcsec;
      cmd.rotvec_rad[1] = lambda_y_ * io::kLambdaLsbArcsec * kRadPerArcsec;
      cmd.rotvec_rad[2] = d.command.arg[0] * io::kLambdaLsbArcsec * kRadPerArcsec;
      break;
  }
  if (!ring_.try_push(cmd)) bump(c_.control_ring_drops);  // policy: drop the newest command, count it
}

std::string CanInputs::status(bool json, Timestamp now) const {
  // This thread is the slot's only writer: its two fields are read here without a race.
  const bool synced = sync_slot_.synced.load(std::memory_order_acquire);
  const double offset_s = static_cast<double>(sync_slot_.fc_minus_daemon_ns.load(std::memory_order_relaxed)) * 1e-9;
  char b[200];
  if (json)
    std::snprintf(b, sizeof b, "{\"synced\": %s, \"fc_minus_daemon_s\": %.6f, \"age_s\": %.1f}", synced ? "true" : "false", offset_s,
                  synced ? (now - last_sync_).to_seconds() : -1.0);
  else if (synced)
    std::snprintf(b, sizeof b, "  time sync  flight computer - daemon %.6f s, last %.1f s ago\n",
                  offset_s, (now - last_sync_).to_seconds());
  else
    std::snprintf(b, sizeof b, "  time sync  none received\n");
  std::string s = b;
  const bool reported = bus_state_since_.ns() != 0;
  const double since_s = reported ? (now - bus_state_since_).to_seconds() : -1.0;
  if (json)
    std::snprintf(b, sizeof b, ", \"can_bus\": {\"state\": \"%s\", \"since_s\": %.1f}", io::to_string(bus_state_), since_s);
  else if (reported)
    std::snprintf(b, sizeof b, "  CAN bus    %s (reported %.1f s ago)\n", io::to_string(bus_state_), since_s);
  else
    std::snprintf(b, sizeof b, "  CAN bus    %s (no controller state reported)\n", io::to_string(bus_state_));
  return s + b;
}

}  // namespace orientd
