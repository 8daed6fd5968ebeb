#include "daemon/runtime/wiring.hpp"

#include <sys/utsname.h>

#include <cstdio>
#include <limits>

#include "daemon/sources/adc_gyro_source.hpp"
#include "daemon/sources/can_trackers.hpp"
#include "daemon/sources/gpio_trigger.hpp"
#include "daemon/sources/output_sinks.hpp"
#include "daemon/sources/serial_trackers.hpp"

namespace orientd {


Timeline make_timeline(const OrientdConfig& cfg, const FeedRule& rule, Timestamp now) {
  Timeline tl;
  tl.first_j = rule.first_index_at_or_after(now);
  tl.t_first = rule.instant(tl.first_j);
  tl.t0 = tl.t_first - rule.period + sim_edge_phase(cfg);
  // run.duration_s = 0 (hardware sources only): until a signal stops it.
  tl.last_tj = cfg.run.duration.ns() == 0 ? Timestamp::from_ns(std::numeric_limits<std::int64_t>::max() / 2)
                                          : tl.t_first + cfg.run.duration;
  return tl;
}

Status open_devices(const OrientdConfig& cfg, RuntimeShared& shared, Wiring& w) {
  // One daemon per status socket and state file, decided before either is touched.
  if (cfg.status.enabled)
    if (Status s = w.status_lock.take(cfg.status.socket); !s) return s;
  if (cfg.persist.enabled)
    if (Status s = w.state_lock.take(cfg.persist.path); !s) return s;

  if (cfg.io.output == OutputSinkKind::kCan)
    if (Status s = w.can_socket.open(cfg.can.interface, cfg.can.fd).prefixed("io.output = \"can\": "); !s) return s;
  if (cfg.io.trigger == TriggerKind::kGpio) {
    utsname un{};
    if (uname(&un) == 0 && !io::gpio_events_on_monotonic(un.release))
      return Status::failure(std::string("io.trigger = \"gpio\": kernel ") + un.release +
                             " stamps GPIO edges on CLOCK_REALTIME (before 5.7), which steps with the wall clock; "
                             "the sample times need CLOCK_MONOTONIC: run a kernel 5.7 or later");
    if (Status s = w.gpio_line.open(cfg.gpio.chip, cfg.gpio.line, "orientd").prefixed("io.trigger = \"gpio\": "); !s) return s;
  }
  w.tracker_intake = std::make_unique<TrackerIntake>(cfg.tracker_link, shared.time_sync, shared.counters);
  if (cfg.io.trackers == TrackerSourceKind::kCan) {
    auto src = std::make_unique<CanTrackerSource>(cfg.tracker_link, *w.tracker_intake, shared.counters);
    if (Status s = src->open().prefixed("io.trackers = \"can\": "); !s) return s;
    w.trackers = std::move(src);
  }
  if (cfg.io.trackers == TrackerSourceKind::kSerial)
    for (int i = 0; i < 2; ++i) {
      const std::string& dev = i == 0 ? cfg.tracker_link.device1 : cfg.tracker_link.device2;
      const std::string context = "io.trackers = \"serial\": tracker " + std::to_string(i + 1) + ": ";
      if (Status s = w.tracker_ports[i].open(dev, cfg.tracker_link.baud).prefixed(context); !s) return s;
    }
  if (cfg.io.gyro == GyroSourceKind::kAds8688) {
    const std::string context = "io.gyro = \"ads8688\": ";
    if (Status s = w.spi.open(cfg.adc.device, 1, static_cast<std::uint32_t>(cfg.adc.speed_hz)).prefixed(context); !s) return s;
    w.adc = std::make_unique<io::Ads8688>(w.spi);
    if (Status s = w.adc->init(to_ads8688(cfg.adc.range)).prefixed(context + cfg.adc.device + ": "); !s) return s;
  }
  return {};
}

void connect_sources(const OrientdConfig& cfg, const EstimatorConfig& est_cfg, const Timeline& tl, RuntimeShared& shared,
                     Wiring& w) {
  const bool gpio = cfg.io.trigger == TriggerKind::kGpio;
  if (gpio) w.trigger = std::make_unique<GpioTrigger>(w.gpio_line, shared.stop_fd.get(), cfg.gpio.timeout, monotonic_now());
  else w.trigger = std::make_unique<TimerTrigger>(tl.t0, est_cfg.gyro.nominal_rate_hz, shared.stop);
  if (w.adc) w.gyro = std::make_unique<AdcGyroSource>(*w.adc, static_cast<std::uint32_t>(cfg.adc.speed_hz));
  else w.gyro = std::make_unique<SimGyroSource>(*w.world, gpio, est_cfg.gyro.nominal_rate_hz);
  if (cfg.io.trackers == TrackerSourceKind::kSerial) {
    io::SerialPort* ports[2] = {&w.tracker_ports[0], &w.tracker_ports[1]};
    w.trackers = std::make_unique<SerialTrackerSource>(ports, *w.tracker_intake, shared.counters);
  } else if (cfg.io.trackers == TrackerSourceKind::kSim) {
    w.trackers = std::make_unique<SimTrackerSource>(*w.world);
  }  // kCan: opened with the devices
  if (cfg.io.output == OutputSinkKind::kStdout)
    w.sink = std::make_unique<FrameRingSink>(*shared.frame_ring, shared.counters.frame_ring_drops);
  else if (cfg.io.output == OutputSinkKind::kCan)
    w.sink = std::make_unique<CanSink>(w.can_socket, shared.can_handoff, shared.counters);
  else
    w.sink = std::make_unique<NullSink>();
}

std::unique_ptr<Services> open_services(const OrientdConfig& cfg, RuntimeShared& shared, const CalibrationState& ground_cal,
                                        const Quat& ground_lambda, const Timeline& tl) {
  auto s = std::make_unique<Services>(cfg, shared, ground_cal, ground_lambda);
  const bool can = cfg.io.output == OutputSinkKind::kCan;
  s->inputs = can && cfg.can.inputs;
  if (s->inputs) {
    if (const Status e = s->can_inputs.open(); !e) std::fprintf(stderr, "orientd: warning: no CAN inputs: %s\n", e.message().c_str());
    else s->inputs_opened = true;
  }
  if (can && cfg.can.housekeeping) {
    if (const Status e = s->can_housekeeping.open(); !e)
      std::fprintf(stderr, "orientd: warning: no CAN housekeeping set: %s\n", e.message().c_str());
    else s->housekeeping_frames = true;
    s->can_housekeeping.start(tl.t_first + Duration::from_ms(50));  // between output sets (t_j + 50 ms)
  }
  if (cfg.status.enabled)
    if (const Status e = s->status.open(cfg.status.socket); !e)
      std::fprintf(stderr, "orientd: warning: no status socket: %s\n", e.message().c_str());
  return s;
}

}  // namespace orientd
