// The daemon's topology in one place (as F Prime's topology file is): from the config, which
// trigger, rate-sensor source, tracker source and sink the run uses, the devices behind them, and
// the services beside them (CAN inputs, the CAN housekeeping set, the status socket). Runtime::run
// only starts, supervises and stops what is wired here.
//
// Three steps, because the run's timeline is fixed only once the threads are ready:
//   open_devices     before the long set-up: instance locks and every device the config names, so
//                    a missing one fails start-up at once;
//   connect_sources  once the timeline is fixed: the trigger, the sources and the sink;
//   open_services    once the threads run: each service that cannot open is a warning, not a
//                    failed start (the estimate still goes out).
#pragma once

#include <memory>

#include "config/orientd_config.hpp"
#include "daemon/services/can_housekeeping.hpp"
#include "daemon/services/can_inputs.hpp"
#include "daemon/services/instance_lock.hpp"
#include "daemon/rt/runtime_shared.hpp"
#include "daemon/sources/sim_sources.hpp"
#include "daemon/sources/sources.hpp"
#include "daemon/services/status_socket.hpp"
#include "daemon/sources/tracker_intake.hpp"
#include "io/ads8688.hpp"
#include "io/gpio_edge_line.hpp"
#include "io/serial_port.hpp"
#include "io/socketcan.hpp"
#include "io/spi_transport.hpp"
#include "pipeline/feed_rule.hpp"
#include "pipeline/status.hpp"

namespace orientd {

// The run's instants on CLOCK_MONOTONIC.
struct Timeline {
  std::int64_t first_j = 0;  // index of the first output
  Timestamp t_first;         // its instant
  Timestamp t0;              // where simulator time 0 sits (the first simulated edge)
  Timestamp last_tj;         // no output after this (run.duration_s; 0: until a signal)
};
// The first output instant shortly after `now`; simulator time 0 half a sample period after the
// instant before it (sim_edge_phase), so truth rows land on the t_j grid, no edge falls on a t_j,
// and the first output is the first t_j after the first sample (as in replay).
Timeline make_timeline(const OrientdConfig& cfg, const FeedRule& rule, Timestamp now);

struct Wiring {
  InstanceLock status_lock, state_lock;  // held for the whole run
  io::CanSocket can_socket;              // io.output = "can"
  io::GpioEdgeLine gpio_line;            // io.trigger = "gpio"
  io::SerialPort tracker_ports[2];       // io.trackers = "serial"
  io::SpidevTransport spi;               // io.gyro = "ads8688"
  std::unique_ptr<io::Ads8688> adc;
  std::unique_ptr<TrackerIntake> tracker_intake;  // serial and CAN tracker links
  std::unique_ptr<SimWorld> world;                // the built-in simulator's pre-computed run

  std::unique_ptr<TriggerSource> trigger;
  std::unique_ptr<GyroSource> gyro;
  std::unique_ptr<TrackerSource> trackers;
  std::unique_ptr<OutputSink> sink;
};

[[nodiscard]] Status open_devices(const OrientdConfig& cfg, RuntimeShared& shared, Wiring& w);
// Needs w.world when any source is simulated.
void connect_sources(const OrientdConfig& cfg, const EstimatorConfig& est_cfg, const Timeline& tl, RuntimeShared& shared,
                     Wiring& w);

struct Services {
  Services(const OrientdConfig& cfg, RuntimeShared& shared, const CalibrationState& ground_cal, const Quat& ground_lambda)
      : can_inputs(cfg, shared.counters, *shared.control_ring, shared.time_sync),
        can_housekeeping(cfg.can, shared.counters, ground_cal, ground_lambda) {}
  CanInputs can_inputs;
  CanHousekeeping can_housekeeping;
  StatusServer status;
  bool inputs = false;              // CAN inputs wanted (commands, time sync): polled, re-opened on failure
  bool inputs_opened = false;       // and opened at start-up (their status is reported)
  bool housekeeping_frames = false; // the 1 Hz CAN housekeeping set goes out
};

std::unique_ptr<Services> open_services(const OrientdConfig& cfg, RuntimeShared& shared, const CalibrationState& ground_cal,
                                        const Quat& ground_lambda, const Timeline& tl);

}  // namespace orientd
