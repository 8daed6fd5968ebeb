// The whole configuration of orientd: one TOML file for the daemon, replay and the simulator's
// scenarios. Plain structs with defaults and units; validated once by `load_config`.
#pragma once

#include <string>
#include <vector>

#include "pipeline/estimator_config.hpp"
#include "pipeline/feed_rule.hpp"

namespace orientd {

struct OutputConfig {
  double rate_hz = 10.0;            // output instants t_j = j / rate_hz + phase on the monotonic timeline
  // Where t_j sits within the period. Not on a multiple of the kernel tick (4 ms at HZ=250, aligned
  // to the monotonic clock): a send on the tick instant waits for the tick's interrupt work, which
  // measured 30–270 µs here (docs/results.md); 2 ms is half a 250 Hz tick.
  Duration phase = Duration::from_ms(2);
};

// The live runtime's timing (daemon/): when the output thread wakes, which inputs a cycle uses.
struct RunConfig {
  Duration duration = Duration::from_s(30);          // 0: until SIGTERM/SIGINT
  // The output thread wakes this long before t_j, computes the estimate for t_j, then sleeps
  // until t_j and sends.
  Duration compute_lead = Duration::from_ms(2);
  // A cycle uses the inputs stamped up to t_j − compute_lead − input_guard: the guard is the time
  // a sample may take from its stamp into the ring, so every cycle sees exactly the inputs its
  // cutoff names and replay can reproduce it. Later arrivals are counted (`late_inputs`).
  Duration input_guard = Duration::from_ms(1);
  // The output thread sleeps until t_j − send_spin and spins on the clock for the rest, so the
  // wake-up latency of the scheduler (tens to hundreds of µs on a stock kernel) does not land on
  // the send time. 0: sleep until t_j. Costs send_spin of one CPU per output period.
  Duration send_spin = Duration::from_ms(1);
  // A frame set sent later than this after t_j is a deadline miss (1 ms at 2 °/s is 7″).
  Duration send_deadline = Duration::from_ms(1);
  Duration status_interval = Duration::from_s(1);
  // A real-time thread whose heartbeat is older than this is unhealthy (no watchdog kick).
  Duration heartbeat_timeout = Duration::from_ms(500);
};

enum class SchedPolicy : int { kOther = 0, kFifo = 1, kRr = 2 };

struct ThreadConfig {
  int cpu = -1;                       // -1: not pinned
  SchedPolicy policy = SchedPolicy::kFifo;
  int priority = 50;                  // 1..99 for fifo/rr, 0 for other
};

struct ThreadsConfig {
  ThreadConfig acquisition{-1, SchedPolicy::kFifo, 80};
  ThreadConfig trackers{-1, SchedPolicy::kFifo, 70};
  ThreadConfig output{-1, SchedPolicy::kFifo, 75};
  int housekeeping_cpu = -1;          // housekeeping is always SCHED_OTHER
  bool lock_memory = true;            // mlockall(MCL_CURRENT | MCL_FUTURE) at start-up
};

// Where samples come from and frames go: the built-in simulator or hardware.
enum class TriggerKind : int { kTimer = 0, kGpio = 1 };
enum class GyroSourceKind : int { kSim = 0, kAds8688 = 1 };
enum class TrackerSourceKind : int { kSim = 0, kSerial = 1, kCan = 2 };
enum class OutputSinkKind : int { kStdout = 0, kNone = 1, kCan = 2 };

struct IoConfig {
  TriggerKind trigger = TriggerKind::kTimer;  // timer: an absolute-deadline timer stands in for the GPIO edge; gpio: gpio.*
  GyroSourceKind gyro = GyroSourceKind::kSim;
  TrackerSourceKind trackers = TrackerSourceKind::kSim;
  OutputSinkKind output = OutputSinkKind::kStdout;  // stdout: frames in can-utils text format; can: SocketCAN
};

// io.trigger = "gpio": the rate sensors' sample-clock line (rising edges, libgpiod).
struct GpioConfig {
  std::string chip = "/dev/gpiochip0";     // the GPIO character device
  int line = 0;                            // line offset on that chip
  Duration timeout = Duration::from_ms(50); // no edge this long: trigger lost (fault)
};

// io.gyro = "ads8688": the rate sensors on channels 0, 1, 2 of a TI ADS8688 on spidev.
enum class AdcRange : int { kBipolar10V24 = 0, kBipolar5V12, kBipolar2V56, kUnipolar10V24, kUnipolar5V12 };
struct AdcConfig {
  std::string device = "/dev/spidev0.0";
  int speed_hz = 10000000;                       // SCLK (the ADS8688 allows up to 17 MHz)
  AdcRange range = AdcRange::kUnipolar5V12;      // 0..5.12 V: analog rate sensors around 2.5 V
};

// Where a tracker result's exposure time on the daemon's timeline comes from.
enum class TrackerTimeSource : int {
  kArrival = 0,  // arrival time - tracker_link.delivery_delay_s
  kFcTime = 1,   // the result's time field, on the flight computer's clock (ns), through the time sync
};

// io.trackers = "serial": each tracker on its own serial line; "can": both on a CAN bus, four
// frames per result from a base ID each (docs/tracker-protocol.md).
struct TrackerLinkConfig {
  std::string device1 = "/dev/ttyS1";          // tracker 1's line
  std::string device2 = "/dev/ttyS2";          // tracker 2's line
  int baud = 460800;
  std::string can_interface = "can0";
  int can_id1 = 0x1A0;                         // tracker 1: can_id1 .. can_id1 + 3
  int can_id2 = 0x1A4;                         // tracker 2: can_id2 .. can_id2 + 3
  TrackerTimeSource time = TrackerTimeSource::kArrival;
  Duration delivery_delay = Duration::from_s(1); // time = "arrival": exposure time = arrival time - this
};

struct CanConfig {
  std::string interface = "can0";     // io.output = "can": the SocketCAN interface
  int output_base_id = 0x180;         // output set: base .. base+6 (classic) or base (FD)
  bool fd = false;
  bool inputs = true;                 // io.output = "can": also receive time sync and commands
  int command_id = 0x190;
  int time_sync_id = 0x191;
  bool housekeeping = true;           // io.output = "can": also the 1 Hz housekeeping set
  int housekeeping_base_id = 0x1B0;   // base .. base+8 (classic) or base (FD)

  // Identifiers each set occupies from its base.
  int output_frames() const { return fd ? 1 : 7; }
  int housekeeping_frames() const { return fd ? 1 : 9; }
};

enum class SimMotion : int { kHold = 0, kOrbital, kConstant, kAccel, kSlew, kSlew2, kOrbitalJitter };

// The built-in simulated sensors (io.* = "sim"): the scenario the simulator plays live.
struct SimConfig {
  SimMotion motion = SimMotion::kSlew;
  int seed = 1;
  double max_rate_deg_s = 1.5;
  double slew_start_s = 10.0;
  double outlier_probability = 0.0;
};

// Persistent calibration (daemon/services/state_file.hpp).
struct PersistConfig {
  bool enabled = false;                                   // the shipped hardware config turns it on
  std::string path = "/var/lib/orientd/calibration.state";  // in systemd's StateDirectory
  Duration interval = Duration::from_s(60);               // save this often, and at shutdown
};

// `orientd status` answers here (daemon/services/status_socket.hpp).
struct StatusConfig {
  bool enabled = true;
  std::string socket = "/run/orientd/status.sock";  // systemd's RuntimeDirectory
};

struct OrientdConfig {
  EstimatorConfig estimator{};
  OutputConfig output{};
  RunConfig run{};
  ThreadsConfig threads{};
  IoConfig io{};
  GpioConfig gpio{};
  AdcConfig adc{};
  TrackerLinkConfig tracker_link{};
  CanConfig can{};
  SimConfig sim{};
  PersistConfig persist{};
  StatusConfig status{};
};

const char* to_string(SimMotion m);

// The feed rule of this configuration's output grid and timing (pipeline/feed_rule.hpp): the
// live output thread, replay and the simulator's runs all take it from here.
inline FeedRule feed_rule(const OrientdConfig& c) {
  return FeedRule{Duration::from_seconds(1.0 / c.output.rate_hz), c.output.phase, c.run.compute_lead + c.run.input_guard};
}
// The estimator's limits that follow from the feed rule: how far past the newest sample an
// output's gyro path may run and still be trusted (the cutoff plus the gap limit).
inline EstimatorConfig with_feed_rule(EstimatorConfig e, const FeedRule& rule) {
  e.gyro.max_extrapolation = rule.cutoff + e.gyro.max_gap;
  return e;
}

struct ConfigError {
  std::string where;    // "file:line:column" (or "file" when there is no position)
  std::string key;      // dotted key, may be empty for syntax errors
  std::string message;  // what is wrong and what is allowed
  std::string format() const;
};

struct ConfigResult {
  OrientdConfig config{};
  std::vector<ConfigError> errors;
  bool ok() const { return errors.empty(); }
};

// Parse and validate TOML text; `name` is used in error positions. `overrides` are KEY=VALUE
// settings (the command line's --set) applied on top of the text before validation: KEY is a
// registry key, VALUE is TOML or a bare word taken as a string; their errors name the override.
ConfigResult load_config_text(std::string_view text, const std::string& name, const std::vector<std::string>& overrides = {});
ConfigResult load_config_file(const std::string& path, const std::vector<std::string>& overrides = {});
// config/default.toml as compiled in (the built-in simulated sensors); `orientd run` without
// --config loads it under the name "<built-in default.toml>".
std::string_view embedded_default_config();

// The effective configuration as TOML (every key, with units in comments). Loading the result
// gives the same config back.
std::string to_toml(const OrientdConfig& cfg);

// Every key: name, unit, default, range, meaning (for docs/config.md and its test).
struct KeyDoc {
  std::string key, type, unit, default_value, range, help;
};
std::vector<KeyDoc> config_keys();

}  // namespace orientd
