#include "daemon/cli/can_capture.hpp"

namespace orientd {

SignalValues output_signals(const EstimatorOutput& x) {
  const Vec3 w = x.omega_body_rad_s / kRadPerArcsec;
  return {{"ORIENTD_TIME.TimeTag", static_cast<double>(x.t.ns() / 1000)},
          {"ORIENTD_Q01.Q0", x.q_inertial_from_body.w()}, {"ORIENTD_Q01.Q1", x.q_inertial_from_body.x()},
          {"ORIENTD_Q23.Q2", x.q_inertial_from_body.y()}, {"ORIENTD_Q23.Q3", x.q_inertial_from_body.z()},
          {"ORIENTD_RATE_XY.OmegaX", w.x()}, {"ORIENTD_RATE_XY.OmegaY", w.y()}, {"ORIENTD_RATE_Z_STATUS.OmegaZ", w.z()},
          {"ORIENTD_RATE_Z_STATUS.Source", static_cast<double>(x.source)},
          {"ORIENTD_RATE_Z_STATUS.Window", x.window}, {"ORIENTD_RATE_Z_STATUS.Flags", static_cast<double>(x.flags & 0xFF)},
          {"ORIENTD_RATE_Z_STATUS.EpochAge", x.epoch_age.to_seconds()},
          {"ORIENTD_ACCURACY.SigmaAttX", x.sigma_attitude_rad.x() / kRadPerArcsec},
          {"ORIENTD_ACCURACY.SigmaAttY", x.sigma_attitude_rad.y() / kRadPerArcsec},
          {"ORIENTD_ACCURACY.SigmaAttZ", x.sigma_attitude_rad.z() / kRadPerArcsec},
          {"ORIENTD_ACCURACY.SigmaRateX", x.sigma_rate_rad_s.x() / kRadPerArcsec},
          {"ORIENTD_ACCURACY.SigmaRateY", x.sigma_rate_rad_s.y() / kRadPerArcsec},
          {"ORIENTD_ACCURACY.SigmaRateZ", x.sigma_rate_rad_s.z() / kRadPerArcsec}};
}

SignalValues housekeeping_signals(const io::HousekeepingValues& h) {
  SignalValues want = {
      {"ORIENTD_HK_STATUS.Health", h.health}, {"ORIENTD_HK_STATUS.Mode", h.mode},
      {"ORIENTD_HK_STATUS.Uptime", h.uptime_s}, {"ORIENTD_HK_STATUS.LastSource", h.last_source},
      {"ORIENTD_HK_TRACKERS.Tracker1State", static_cast<double>(h.tracker_state[0])},
      {"ORIENTD_HK_TRACKERS.Tracker1Age", h.tracker_age_ds[0] * 0.1},
      {"ORIENTD_HK_TRACKERS.Tracker2State", static_cast<double>(h.tracker_state[1])},
      {"ORIENTD_HK_TRACKERS.Tracker2Age", h.tracker_age_ds[1] * 0.1}, {"ORIENTD_HK_TRACKERS.Window", h.window},
      {"ORIENTD_HK_TRACKERS.LambdaUpdates", h.lambda_updates}, {"ORIENTD_HK_COUNTERS1.MissedEdges", h.missed_edges},
      {"ORIENTD_HK_COUNTERS1.DeadlineMisses", h.deadline_misses}, {"ORIENTD_HK_COUNTERS1.RingDrops", h.ring_drops},
      {"ORIENTD_HK_COUNTERS1.TriggerTimeouts", h.trigger_timeouts},
      {"ORIENTD_HK_COUNTERS2.TrackerFramesRejected", h.tracker_frames_rejected},
      {"ORIENTD_HK_COUNTERS2.TrackerResultsRejected", h.tracker_results_rejected},
      {"ORIENTD_HK_COUNTERS2.CanRxRejected", h.can_rx_rejected}, {"ORIENTD_HK_COUNTERS2.CanTxFailures", h.can_tx_failures},
      {"ORIENTD_HK_LAMBDA.LambdaX", h.lambda_rotvec_arcsec[0]}, {"ORIENTD_HK_LAMBDA.LambdaY", h.lambda_rotvec_arcsec[1]},
      {"ORIENTD_HK_LAMBDA.LambdaZ", h.lambda_rotvec_arcsec[2]}};
  for (int k = 0; k < 3; ++k) {
    const std::string m = "ORIENTD_HK_SENSOR" + std::to_string(k + 1) + ".";
    const auto& c = h.sensor[static_cast<std::size_t>(k)];
    want.insert(want.end(), {{m + "OffsetCorrection", c.offset_arcsec_s}, {m + "ScaleCorrection", c.scale_ppm},
                             {m + "OffsetUpdates", c.offset_updates}, {m + "ScaleUpdates", c.scale_updates}});
  }
  return want;
}

}  // namespace orientd
