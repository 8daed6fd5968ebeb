#include "daemon/services/can_housekeeping.hpp"

#include "pipeline/quat.hpp"

namespace orientd {
namespace {

constexpr Duration kSilentAfter = Duration::from_s(3);  // three missed 1 Hz results

template <class T>
T low(std::uint64_t v) { return static_cast<T>(v); }  // counters go out modulo the field's width

}  // namespace

io::HousekeepingValues housekeeping_values(const HousekeepingInputs& in, const CalibrationState& ground_cal,
                                           const Quat& ground_lambda) {
  const RuntimeCounterValues& c = in.counters;
  const EstimatorCounters& e = in.snapshot.counters;
  io::HousekeepingValues v;
  v.health = in.health;
  v.mode = in.snapshot.tracker_mode;
  v.uptime_s = in.uptime.ns() > 0 ? static_cast<std::uint32_t>(in.uptime.ns() / 1000000000) : 0;
  v.last_source = in.snapshot.last.source;
  for (int i = 0; i < 2; ++i) {
    const std::int64_t at = in.tracker_last_arrival_ns[i];
    const Duration age = in.now - Timestamp::from_ns(at);
    const auto k = static_cast<std::size_t>(i);
    if (at == 0) {
      v.tracker_state[k] = io::TrackerState::kNone;
    } else if (age > kSilentAfter) {
      v.tracker_state[k] = io::TrackerState::kSilent;
    } else {
      v.tracker_state[k] = in.tracker_last_valid[i] ? io::TrackerState::kValid : io::TrackerState::kFlaggedInvalid;
    }
    const std::int64_t ds = at == 0 ? 255 : age.ns() / 100000000;
    v.tracker_age_ds[k] = static_cast<std::uint8_t>(ds < 0 ? 0 : ds > 255 ? 255 : ds);
  }
  v.window = static_cast<std::uint8_t>(in.snapshot.last.window < 0 ? 0 : in.snapshot.last.window > 255 ? 255 : in.snapshot.last.window);
  v.lambda_updates = low<std::uint16_t>(e.lambda_updates);
  v.missed_edges = low<std::uint16_t>(c.missed_edges);
  v.deadline_misses = low<std::uint16_t>(c.deadline_misses);
  v.ring_drops = low<std::uint16_t>(c.gyro_ring_drops + c.tracker_ring_drops + c.output_ring_drops + c.frame_ring_drops +
                                    c.record_drops + c.control_ring_drops);
  v.trigger_timeouts = low<std::uint8_t>(c.trigger_timeouts);
  v.tracker_frames_rejected = low<std::uint16_t>(c.tracker_bad_frames + c.tracker_incomplete_sets + c.tracker_id_mismatch);
  v.tracker_results_rejected =
      low<std::uint16_t>(e.tracker_rejected_id + e.tracker_rejected_quat + e.tracker_rejected_time + e.tracker_rejected_stale +
                         e.tracker_duplicate + e.tracker_out_of_order + e.tracker_outlier + e.tracker_outlier_cond4);
  v.can_rx_rejected = low<std::uint16_t>(c.can_rx_bad_frames + c.can_rx_stale_counter + c.command_sequence_errors + c.commands_refused);
  v.can_tx_failures = low<std::uint8_t>(c.can_queue_full + c.can_write_errors + c.hk_send_failures);
  const CalibrationState& cal = in.snapshot.calibration;
  for (std::size_t s = 0; s < 3; ++s) {
    const double k = cal.params.scale_per_rad_s[s], kg = ground_cal.params.scale_per_rad_s[s];
    io::SensorCalibrationHk& h = v.sensor[s];
    // Offsets compared as the body rate they stand for: b / k.
    h.offset_arcsec_s = (k != 0 && kg != 0) ? (cal.params.offset[s] / k - ground_cal.params.offset[s] / kg) / kRadPerArcsec : 0;
    h.scale_ppm = kg != 0 ? (k / kg - 1.0) * 1e6 : 0;
    h.offset_updates = cal.offset_updates[s];
    h.scale_updates = cal.scale_updates[s];
  }
  const Quat lambda = quat_wxyz(in.snapshot.lambda[0], in.snapshot.lambda[1], in.snapshot.lambda[2], in.snapshot.lambda[3]);
  const Vec3 d = error_rotvec(ground_lambda, lambda) / kRadPerArcsec;  // Λ = Λ_ground ⊗ exp(d), as command 0x02/0x03
  v.lambda_rotvec_arcsec = {d.x(), d.y(), d.z()};
  return v;
}

void CanHousekeeping::send(const HousekeepingInputs& in) {
  while (next_ <= in.now) next_ += Duration::from_s(1);
  const io::HousekeepingFrames f =
      io::encode_housekeeping(housekeeping_values(in, ground_cal_, ground_lambda_), counter_++,
                              static_cast<std::uint32_t>(cfg_.housekeeping_base_id), cfg_.fd);
  bool all = true;
  for (std::size_t i = 0; i < f.count; ++i)
    if (const auto r = sock_.write(f.frames[i]); r != io::CanSocket::Write::kOk) {
      bump(c_.hk_send_failures);
      if (r == io::CanSocket::Write::kError) reopen_.failed(in.now);
      all = false;
    }
  if (all) bump(c_.hk_sets_sent);
}

void CanHousekeeping::maintain(Timestamp now) {
  reopen_.maybe_settled(now);
  reopen_if_due(reopen_, now, "CAN housekeeping set", c_.can_reopens, c_.can_reopen_failures,
                [&] { return sock_.open(cfg_.interface, cfg_.fd); });
}

}  // namespace orientd
