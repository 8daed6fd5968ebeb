#include "daemon/cli/feed_command.hpp"

#include <atomic>
#include "daemon/cli/subcommands.hpp"
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <thread>

#include "config/orientd_config.hpp"
#include "daemon/rt/clock.hpp"
#include "daemon/sources/sim_sources.hpp"
#include "daemon/services/status_socket.hpp"
#include "io/command_codec.hpp"
#include "io/socketcan.hpp"
#include "io/tracker_can.hpp"

namespace orientd {
namespace {

// SIGTERM or SIGINT ends the feed early with its summary (a test script stops it when its own
// stimulus ends); the handler only sets this flag, and the sleeps below return on it.
std::atomic<bool> g_feed_stop{false};
extern "C" void on_feed_stop(int) { g_feed_stop.store(true, std::memory_order_relaxed); }

void install_stop_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_feed_stop;  // no SA_RESTART: clock_nanosleep returns EINTR
  sigemptyset(&sa.sa_mask);
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGINT, &sa, nullptr);
}

// Sleeps until t; false when a stop signal came first.
bool sleep_or_stop(Timestamp t) {
  const timespec ts = to_timespec(t);
  while (!g_feed_stop.load(std::memory_order_relaxed)) {
    if (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) != EINTR) return true;
  }
  return false;
}

std::int64_t json_int(const std::string& answer, const std::string& key, bool& found) {
  const std::string k = "\"" + key + "\": ";
  const auto at = answer.find(k);
  found = at != std::string::npos;
  return found ? std::strtoll(answer.c_str() + at + k.size(), nullptr, 10) : 0;
}

// Waits up to 30 s for the daemon's status to name its simulator's epoch and run length (the
// world depends on both: the same seed with another run length draws differently).
bool sim_epoch(const std::string& socket, Timestamp& t0, Duration& run) {
  for (int i = 0; i < 300; ++i) {
    std::string answer;
    if (query_status(socket, true, answer).ok()) {
      bool a = false, b = false;
      t0 = Timestamp::from_ns(json_int(answer, "sim_epoch_ns", a));
      run = Duration::from_ns(json_int(answer, "sim_run_ns", b));
      return a && b;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return false;
}

}  // namespace

int run_feed_trackers_command(const FeedOptions& o) {
  const ConfigResult r = load_config_file(o.config_path);
  if (!r.ok()) return std::fprintf(stderr, "orientd feed-trackers: %s\n", r.errors.front().format().c_str()), 1;
  OrientdConfig cfg = r.config;
  if (cfg.io.gyro != GyroSourceKind::kSim)
    return std::fprintf(stderr, "orientd feed-trackers: the daemon's gyro must be simulated (io.gyro = \"sim\")\n"), 1;
  install_stop_handlers();
  Timestamp t0;
  if (!sim_epoch(o.status_socket, t0, cfg.run.duration))
    return std::fprintf(stderr, "orientd feed-trackers: no simulator epoch from %s\n", o.status_socket.c_str()), 1;
  std::unique_ptr<SimWorld> world = make_sim_world(cfg, cfg.run.duration);
  shift_sim_world(*world, t0);
  io::CanSocket sock;
  if (const Status e = sock.open(o.interface, false); !e) return std::fprintf(stderr, "orientd feed-trackers: %s\n", e.message().c_str()), 1;

  const io::InputCodecConfig inputs{static_cast<std::uint32_t>(cfg.can.command_id), static_cast<std::uint32_t>(cfg.can.time_sync_id)};
  const std::uint32_t base[2] = {static_cast<std::uint32_t>(cfg.tracker_link.can_id1), static_cast<std::uint32_t>(cfg.tracker_link.can_id2)};
  const std::int64_t offset_ns = std::llround(o.fc_offset_s * 1e9);
  const Timestamp start = monotonic_now();
  // Until the daemon's simulated run ends (its last output), or --duration.
  Timestamp end = t0 + cfg.run.duration;
  if (o.duration_s > 0 && start + Duration::from_seconds(o.duration_s) < end) end = start + Duration::from_seconds(o.duration_s);
  std::uint64_t results = 0, skipped = 0, syncs = 0, failures = 0;
  std::uint8_t sync_counter = 0, seq[2] = {0, 0};
  Timestamp next_sync = start;
  auto send = [&](const io::CanFrame& f) {
    if (sock.write(f) != io::CanSocket::Write::kOk) ++failures;
  };
  auto sync_until = [&](Timestamp t) {
    while (next_sync <= t && next_sync < end) {
      if (!sleep_or_stop(next_sync)) return false;
      const std::int64_t fc_us = (monotonic_now().ns() + offset_ns) / 1000;
      send(io::encode_time_sync({sync_counter++, static_cast<std::uint64_t>(fc_us)}, inputs));
      ++syncs;
      next_sync += Duration::from_s(1);
    }
    return true;
  };
  for (const TrackerSample& s : world->data.trackers) {
    if (s.t_arrival >= end) break;
    if (s.t_arrival < start) {  // arrived before the feed began: those are lost, as on a real bus
      ++skipped;
      continue;
    }
    if (!sync_until(s.t_arrival) || !sleep_or_stop(s.t_arrival)) break;
    io::TrackerMessage m;
    const int k = s.tracker == 2 ? 1 : 0;
    m.tracker_id = static_cast<std::uint8_t>(s.tracker);
    m.sequence = seq[k]++;
    m.status = s.valid ? io::kTrackerStatusValid : 0;
    m.stars = 20;
    m.t_exposure_tracker_ns = static_cast<std::uint64_t>(s.t_exposure.ns() + offset_ns);
    const Quat& q = s.q_inertial_from_st;
    m.q = {q.w(), q.x(), q.y(), q.z()};
    for (const io::CanFrame& f : io::encode_tracker_can(m, base[k])) send(f);
    ++results;
  }
  if (!g_feed_stop.load(std::memory_order_relaxed)) sync_until(end);
  std::printf("feed-trackers: %llu results sent, %llu before the start skipped, %llu time syncs, %llu frames refused%s\n",
              static_cast<unsigned long long>(results), static_cast<unsigned long long>(skipped),
              static_cast<unsigned long long>(syncs), static_cast<unsigned long long>(failures),
              g_feed_stop.load(std::memory_order_relaxed) ? " (stopped by a signal)" : "");
  return failures == 0 && results > 0 ? 0 : 1;
}

Subcommand add_feed_trackers_subcommand(CLI::App& parent) {
  auto* feed = parent.add_subcommand(
      "feed-trackers", "test tool: the flight computer's time sync and both trackers on CAN, from a running daemon's simulated world");
  auto o = std::make_shared<FeedOptions>();
  feed->add_option("--config", o->config_path, "the daemon's config (same simulator)")->required();
  feed->add_option("--socket", o->status_socket, "the daemon's status socket")->required();
  feed->add_option("--interface", o->interface, "CAN interface")->capture_default_str();
  feed->add_option("--fc-offset", o->fc_offset_s, "s: the flight computer's clock minus CLOCK_MONOTONIC")->capture_default_str();
  feed->add_option("--duration", o->duration_s, "s to feed (default: until the simulated results run out)")->check(seconds_check());
  return {feed, [o] { return run_feed_trackers_command(*o); }};
}

}  // namespace orientd
