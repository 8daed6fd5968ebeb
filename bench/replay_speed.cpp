// Replay speed of the estimator alone (inputs in memory, no CSV): simulated seconds per wall
// second on one core, median of repeated runs. With --once it replays once and exits, for
//   valgrind --tool=callgrind --toggle-collect='*replay_once*' replay_speed --once
// which counts the instructions of the estimator only (scripts/bench-replay does both).
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>

#include "pipeline/replay.hpp"
#include "sim/scenario.hpp"

using namespace orientd;

__attribute__((noinline)) std::size_t replay_once(const sim::ScenarioData& d) {
  auto est = make_estimator(d.config);
  std::size_t n = 0;
  double sink = 0;
  replay(*est, d.gyro, d.trackers, d.feed, [&](const EstimatorOutput& o) {
    ++n;
    sink += o.q_inertial_from_body.w();
  });
  return n + (sink > 1e300 ? 1 : 0);
}

int main(int argc, char** argv) {
  CLI::App app{"estimator replay speed"};
  bool once = false;
  double duration = 600;
  int repeats = 7;
  std::string motion = "slew", kind = "joint";
  app.add_flag("--once", once, "replay once (for callgrind)");
  app.add_option("--duration", duration, "simulated seconds");
  app.add_option("--repeats", repeats, "timed runs (median reported)");
  app.add_option("--motion", motion, "scenario motion");
  app.add_option("--kind", kind, "estimator.kind")->check(CLI::IsMember({"joint", "kalman"}));
  CLI11_PARSE(app, argc, argv);
  sim::ScenarioSpec s;
  s.motion = motion;
  s.duration_s = duration;
  s.base_config.kind = kind;
  const auto d = sim::generate(s);
  if (once) {
    const auto n = replay_once(d);
    std::printf("replayed %.0f simulated s (%zu outputs)\n", duration, n);
    return 0;
  }
  std::vector<double> speeds;
  for (int i = 0; i < repeats; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    replay_once(d);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    speeds.push_back(duration / wall);
  }
  std::sort(speeds.begin(), speeds.end());
  std::printf("replay speed (%s): median %.0f simulated s per wall s (min %.0f, max %.0f, %d runs of %.0f s, motion %s)\n",
              kind.c_str(), speeds[speeds.size() / 2], speeds.front(), speeds.back(), repeats, duration, motion.c_str());
  return 0;
}
