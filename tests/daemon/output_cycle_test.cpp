// The output thread's cycle driven one step at a time on a virtual clock, without its thread:
// which inputs a cycle feeds (cutoff and guard), the lateness count, deadline misses, commands
// (mode, calibration reset), the flight-computer time flag and the losses at full rings.
#include "daemon/runtime/output_cycle.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "tests/daemon/virtual_clock.hpp"

namespace orientd {
namespace {

using test::VirtualClock;

// Remembers what it was fed; every output is stamped t_j.
class FakeEstimator final : public Estimator {
 public:
  void on_gyro(const GyroSample& s) override { gyro.push_back(s.t); }
  void on_tracker(const TrackerSample& s) override { trackers.push_back(s.tracker); }
  EstimatorOutput output_at(Timestamp t_j) override {
    EstimatorOutput o;
    o.t = t_j;
    o.source = OutputSource::kPredict;
    return o;
  }
  const EstimatorCounters& counters() const override { return counters_; }
  CalibrationState calibration() const override { return {}; }
  bool import_calibration(const CalibrationState&) override { return ++imports, accept; }
  Quat lambda() const override { return lambda_; }
  std::optional<double> measured_slow_sigma_rad() const override { return std::nullopt; }
  bool set_lambda(const Quat& q) override {
    if (accept) lambda_ = q;
    return accept;
  }

  std::vector<Timestamp> gyro;
  std::vector<int> trackers;
  int imports = 0;
  bool accept = true;

 private:
  EstimatorCounters counters_{};
  Quat lambda_ = quat_identity();
};

// Keeps each set; a send can take time on the clock (a slow bus driver).
class CaptureSink final : public OutputSink {
 public:
  explicit CaptureSink(VirtualClock& clock) : clock_(clock) {}
  bool send(const io::OutputFrames& f) noexcept override {
    sets.push_back(f);
    clock_.advance(takes);
    return ok;
  }
  std::vector<io::OutputFrames> sets;
  Duration takes{};
  bool ok = true;

 private:
  VirtualClock& clock_;
};

Timestamp ms(std::int64_t v) { return Timestamp::from_ns(v * 1000000); }

class OutputCycleTest : public ::testing::Test {
 protected:
  OutputCycleTest() {
    cfg.output.rate_hz = 10;
    cfg.output.phase = Duration{};
    cfg.run.compute_lead = Duration::from_ms(2);
    cfg.run.input_guard = Duration::from_ms(1);  // cutoff 3 ms
    cfg.run.send_deadline = Duration::from_ms(1);
    cfg.run.send_spin = Duration::from_ms(1);
    settings = OutputCycleSettings::from(cfg, CalibrationState{}, quat_identity());
  }
  OutputCycle& cycle(bool recording = true) {
    c = std::make_unique<OutputCycle>(
        settings, est,
        OutputCycleLinks{*gyro_ring, *tracker_ring, *commands, *outputs, recording ? rec_gyro.get() : nullptr,
                         recording ? rec_trackers.get() : nullptr, sink, time_sync, snapshot, counters, hist, health});
    return *c;
  }
  // Wakes for output j exactly on time (plus `late`) and runs its cycle.
  void run_cycle(std::int64_t j, Duration late = Duration{}) {
    clock.set(c->wake_time(j) + late);
    c->step(j, clock);
  }
  void push_gyro(Timestamp t) { ASSERT_TRUE(gyro_ring->try_push(GyroEntry{GyroSample{t, {}}, t})); }
  void push_tracker(int tracker, Timestamp arrival) {
    TrackerSample s;
    s.tracker = tracker;
    s.t_arrival = arrival;
    s.t_exposure = arrival - Duration::from_ms(900);
    s.valid = true;
    ASSERT_TRUE(tracker_ring->try_push(TrackerEntry{to_wire(s), arrival}));
  }
  std::uint64_t count(const std::atomic<std::uint64_t>& a) const { return a.load(); }

  OrientdConfig cfg;
  OutputCycleSettings settings;
  VirtualClock clock{ms(0)};
  FakeEstimator est;
  CaptureSink sink{clock};
  std::unique_ptr<GyroRing> gyro_ring = std::make_unique<GyroRing>();
  std::unique_ptr<TrackerRing> tracker_ring = std::make_unique<TrackerRing>();
  std::unique_ptr<ControlRing> commands = std::make_unique<ControlRing>();
  std::unique_ptr<OutputRing> outputs = std::make_unique<OutputRing>();
  std::unique_ptr<RecordGyroRing> rec_gyro = std::make_unique<RecordGyroRing>();
  std::unique_ptr<RecordTrackerRing> rec_trackers = std::make_unique<RecordTrackerRing>();
  TimeSyncSlot time_sync;
  SnapshotSlot snapshot;
  RuntimeCounters counters;
  RuntimeHistograms hist;
  ThreadHealth health;
  std::unique_ptr<OutputCycle> c;
};

TEST_F(OutputCycleTest, FeedsExactlyTheInputsUpToTheCutoff) {
  OutputCycle& oc = cycle();
  ASSERT_EQ(settings.rule.cutoff, Duration::from_ms(3));  // compute lead + input guard
  // Output 10 is at 1000 ms: it may use stamps up to 997 ms.
  push_gyro(ms(996));
  push_gyro(ms(997));                                    // on the cutoff: used
  push_gyro(ms(997) + Duration::from_ns(1));             // 1 ns past it: left for the next cycle
  push_gyro(ms(998) + Duration::from_us(500));           // inside the guard (after t_j − 3 ms, before the wake-up)
  push_tracker(1, ms(997));
  run_cycle(10);
  EXPECT_EQ(est.gyro, (std::vector<Timestamp>{ms(996), ms(997)}));
  EXPECT_EQ(est.trackers, std::vector<int>{1});
  EXPECT_EQ(gyro_ring->size_approx(), 2u);
  EXPECT_EQ(count(counters.late_inputs), 0u);
  // The next cycle takes the two left behind; they were not late (their stamps are after 997 ms).
  run_cycle(11);
  EXPECT_EQ(est.gyro.size(), 4u);
  EXPECT_EQ(count(counters.late_inputs), 0u);
  EXPECT_EQ(oc.cycles(), 2u);
  EXPECT_EQ(count(counters.output_cycles), 2u);
}

TEST_F(OutputCycleTest, MergesGyroAndTrackersInStampOrderGyroFirstOnTies) {
  cycle();
  push_gyro(ms(990));
  push_gyro(ms(995));
  push_tracker(2, ms(995));
  push_tracker(1, ms(993));
  // A ring is FIFO: the merge looks at both fronts. Gyro 990 < tracker 2 at 995 and ties go to
  // the gyro, so: 990, 995, then tracker 2; tracker 1 at 993 comes behind tracker 2 in its ring.
  run_cycle(10);
  EXPECT_EQ(est.gyro, (std::vector<Timestamp>{ms(990), ms(995)}));
  EXPECT_EQ(est.trackers, (std::vector<int>{2, 1}));
}

TEST_F(OutputCycleTest, InputsArrivingAfterTheirCycleAreFedNextAndCountedLate) {
  cycle();
  run_cycle(10);  // nothing there yet
  // Stamped within output 10's cutoff (≤ 997 ms) but pushed only after that cycle fed.
  push_gyro(ms(996));
  push_tracker(1, ms(997));
  push_gyro(ms(1050));  // in time for output 11
  run_cycle(11);
  EXPECT_EQ(est.gyro.size(), 2u);
  EXPECT_EQ(est.trackers.size(), 1u);
  EXPECT_EQ(count(counters.late_inputs), 2u);  // the 996 ms sample and the tracker row
}

TEST_F(OutputCycleTest, SendsAtTjAndCountsADeadlineMissAndAMissedTick) {
  cycle();
  run_cycle(10);
  ASSERT_EQ(sink.sets.size(), 1u);
  OutputWire w;
  ASSERT_TRUE(outputs->try_pop(w));
  EXPECT_EQ(w.t_ns, ms(1000).ns());
  EXPECT_EQ(w.sent_ns, ms(1000).ns());  // the spin ends on t_j
  EXPECT_EQ(count(counters.deadline_misses), 0u);

  sink.takes = Duration::from_ms(2);  // the send returns 2 ms after t_j: past the 1 ms deadline
  run_cycle(11);
  EXPECT_EQ(count(counters.deadline_misses), 1u);
  EXPECT_EQ(count(counters.missed_ticks), 0u);
  ASSERT_TRUE(outputs->try_pop(w));
  EXPECT_EQ(w.sent_ns, ms(1102).ns());

  // Woken 60 ms late: the computation ends after t_j (an overrun) and the send is more than half
  // a period late (a missed tick); the lateness is recorded in the output.
  sink.takes = Duration{};
  run_cycle(12, Duration::from_ms(60));
  EXPECT_EQ(count(counters.deadline_misses), 2u);
  EXPECT_EQ(count(counters.missed_ticks), 1u);
  EXPECT_EQ(count(counters.compute_overruns), 1u);
  ASSERT_TRUE(outputs->try_pop(w));
  EXPECT_EQ(w.wake_late_ns, Duration::from_ms(60).ns());

  sink.ok = false;
  run_cycle(13);
  EXPECT_EQ(count(counters.sink_failures), 1u);
}

TEST_F(OutputCycleTest, ModeCommandLeavesTheOtherTrackerOutCountedAndUnrecorded) {
  OutputCycle& oc = cycle();
  ControlCommand cmd;
  cmd.kind = ControlCommand::kSelectMode;
  cmd.mode = io::TrackerMode::kTracker1Only;
  ASSERT_TRUE(commands->try_push(cmd));
  push_tracker(1, ms(990));
  push_tracker(2, ms(991));
  push_tracker(2, ms(992));
  run_cycle(10);
  EXPECT_EQ(oc.tracker_mode(), io::TrackerMode::kTracker1Only);
  EXPECT_EQ(est.trackers, std::vector<int>{1});
  EXPECT_EQ(count(counters.tracker_mode_dropped), 2u);
  EXPECT_EQ(count(counters.commands_applied), 1u);
  EXPECT_EQ(rec_trackers->size_approx(), 1u);  // a replay of the recording sees what the estimator saw
  EXPECT_EQ(snapshot.load().tracker_mode, static_cast<std::uint8_t>(io::TrackerMode::kTracker1Only));

  cmd.mode = io::TrackerMode::kBoth;
  ASSERT_TRUE(commands->try_push(cmd));
  push_tracker(2, ms(1090));
  run_cycle(11);
  EXPECT_EQ(est.trackers, (std::vector<int>{1, 2}));
  EXPECT_EQ(count(counters.tracker_mode_dropped), 2u);
}

TEST_F(OutputCycleTest, CalibrationCommandsAppliedOrRefusedAndCounted) {
  cycle();
  ControlCommand reset;
  reset.kind = ControlCommand::kResetCalibration;
  ControlCommand lambda;
  lambda.kind = ControlCommand::kSetLambda;
  lambda.rotvec_rad[2] = 1e-4;
  ASSERT_TRUE(commands->try_push(reset));
  ASSERT_TRUE(commands->try_push(lambda));
  run_cycle(10);
  EXPECT_EQ(est.imports, 1);
  EXPECT_NEAR(est.lambda().z(), 0.5e-4, 1e-12);  // Λ = Λ_ground ⊗ exp(rotvec), Λ_ground = identity
  EXPECT_EQ(count(counters.commands_applied), 2u);
  est.accept = false;
  ASSERT_TRUE(commands->try_push(reset));
  run_cycle(11);
  EXPECT_EQ(count(counters.commands_refused), 1u);
}

TEST_F(OutputCycleTest, AfterTimeSyncTheFramesCarryFlightComputerTimeAndTheFlag) {
  cycle();
  run_cycle(10);
  time_sync.fc_minus_daemon_ns.store(Duration::from_s(5000).ns());
  time_sync.synced.store(true);
  run_cycle(11);
  ASSERT_EQ(sink.sets.size(), 2u);
  const auto before = io::decode_output(std::span(sink.sets[0].frames.data(), sink.sets[0].count), settings.codec);
  const auto after = io::decode_output(std::span(sink.sets[1].frames.data(), sink.sets[1].count), settings.codec);
  ASSERT_TRUE(before && after);
  EXPECT_EQ(before->output.flags & kFlagFcTime, 0u);
  EXPECT_NE(after->output.flags & kFlagFcTime, 0u);
  EXPECT_EQ(after->output.t, ms(1100) + Duration::from_s(5000));
  EXPECT_EQ(after->counter, before->counter + 1);
  // output.csv and the recording stay on the daemon's timeline, unflagged.
  OutputWire w;
  ASSERT_TRUE(outputs->try_pop(w));
  ASSERT_TRUE(outputs->try_pop(w));
  EXPECT_EQ(w.t_ns, ms(1100).ns());
  EXPECT_EQ(w.flags & kFlagFcTime, 0u);
}

TEST_F(OutputCycleTest, FullRingsDropTheNewestAndCount) {
  cycle();
  // The output ring full (supervisor stalled): the output still goes to the bus.
  OutputWire filler;
  while (outputs->try_push(filler)) {
  }
  // The record ring full: the estimator is still fed.
  GyroSample g;
  while (rec_gyro->try_push(g)) {
  }
  push_gyro(ms(990));
  run_cycle(10);
  EXPECT_EQ(count(counters.output_ring_drops), 1u);
  EXPECT_EQ(count(counters.record_drops), 1u);
  EXPECT_EQ(est.gyro.size(), 1u);
  EXPECT_EQ(sink.sets.size(), 1u);
}

TEST_F(OutputCycleTest, NotRecordingWritesNoRecordRings) {
  cycle(false);
  push_gyro(ms(990));
  push_tracker(1, ms(991));
  run_cycle(10);
  EXPECT_EQ(rec_gyro->size_approx(), 0u);
  EXPECT_EQ(rec_trackers->size_approx(), 0u);
  EXPECT_EQ(est.gyro.size(), 1u);
}

TEST_F(OutputCycleTest, RunStopsAfterTheLastInstant) {
  OutputCycle& oc = cycle();
  std::atomic<bool> stop{false};
  oc.run(10, ms(1300), stop, clock);  // outputs 10..13
  EXPECT_EQ(oc.cycles(), 4u);
  EXPECT_FALSE(health.running.load());
  EXPECT_EQ(health.heartbeat_ns.load(), clock.peek().ns());
}

}  // namespace
}  // namespace orientd
