// docs/orientd.dbc against the codecs: frames in can-utils text (a committed capture and fresh
// encodings) decoded signal by signal with the DBC's own start bits, lengths, signs and factors,
// and compared with the values that went in: the output set, the housekeeping set, commands and
// time sync, and both trackers' frames. Every frame and every signal of the DBC is exercised, so
// the DBC cannot drift from the codecs.
#include <gtest/gtest.h>

#include <cctype>
#include <fstream>

#include <fstream>
#include <map>
#include <optional>
#include <sstream>

#include "io/can_frame.hpp"
#include "io/dbc.hpp"
#include "io/command_codec.hpp"
#include "io/housekeeping_codec.hpp"
#include "io/output_codec.hpp"
#include "io/tracker_can.hpp"
#include "tests/io/sample_tracker_message.hpp"

using namespace orientd;
using namespace orientd::io;

namespace {

using Signal = DbcSignal;
using Message = DbcMessage;

Dbc load_dbc(const std::string& path) {
  Dbc d;
  if (const Status s = io::load_dbc(path, d); !s) ADD_FAILURE() << s.message();
  return d;
}

EstimatorOutput make_output(int k) {
  EstimatorOutput o;
  o.t = Timestamp::from_ns(7829502000000 + 100000000LL * k);
  o.q_inertial_from_body = exp_rotvec(Vec3(0.3 * k - 1.0, 0.7, -0.2 * k).normalized() * (0.4 * k + 0.1));
  if (o.q_inertial_from_body.w() < 0) o.q_inertial_from_body.coeffs() *= -1.0;
  o.omega_body_rad_s = Vec3(0.026 - 0.01 * k, -1.2e-4 * k, 3.0e-3) ;
  o.source = static_cast<OutputSource>(k % 4);
  o.window = 4 + k;
  o.flags = static_cast<std::uint32_t>(0x5A >> (k % 3));
  o.epoch_age = Duration::from_ms(1100 + 100 * k);
  o.sigma_attitude_rad = Vec3(1.2 + k, 0.3 * k, 40.0 - k) * kRadPerArcsec;
  o.sigma_rate_rad_s = Vec3(0.5 + 0.1 * k, 20.0, 3.3 * k) * kRadPerArcsec;
  return o;
}

void check_set(const std::map<std::uint32_t, Message>& dbc, const std::vector<CanFrame>& frames, const EstimatorOutput& o) {
  std::map<std::string, double> v;
  for (const CanFrame& f : frames) {
    const auto it = dbc.find(f.id);
    ASSERT_NE(it, dbc.end()) << "frame " << std::hex << f.id << " not in the DBC";
    for (const Signal& s : it->second.signals) v[it->second.name + "." + s.name] = decode_signal(f, s);
  }
  const double q_lsb = 1.0 / 67108864.0;
  EXPECT_EQ(v["ORIENTD_TIME.TimeTag"], static_cast<double>(o.t.ns() / 1000));  // µs
  const Quat& q = o.q_inertial_from_body;
  EXPECT_NEAR(v["ORIENTD_Q01.Q0"], q.w(), q_lsb);
  EXPECT_NEAR(v["ORIENTD_Q01.Q1"], q.x(), q_lsb);
  EXPECT_NEAR(v["ORIENTD_Q23.Q2"], q.y(), q_lsb);
  EXPECT_NEAR(v["ORIENTD_Q23.Q3"], q.z(), q_lsb);
  const Vec3 w_as = o.omega_body_rad_s / kRadPerArcsec;
  EXPECT_NEAR(v["ORIENTD_RATE_XY.OmegaX"], w_as.x(), 0.005);
  EXPECT_NEAR(v["ORIENTD_RATE_XY.OmegaY"], w_as.y(), 0.005);
  EXPECT_NEAR(v["ORIENTD_RATE_Z_STATUS.OmegaZ"], w_as.z(), 0.005);
  EXPECT_EQ(v["ORIENTD_RATE_Z_STATUS.Source"], static_cast<double>(o.source));
  EXPECT_EQ(v["ORIENTD_RATE_Z_STATUS.Window"], o.window);
  EXPECT_EQ(v["ORIENTD_RATE_Z_STATUS.Flags"], o.flags & 0xFF);
  EXPECT_NEAR(v["ORIENTD_RATE_Z_STATUS.EpochAge"], static_cast<double>(o.epoch_age.ns() / 100000000) * 0.1, 1e-9);
  // The σ as the codec decodes them (0.1″ and 0.1 ″/s per count, at least one count when stated).
  const Vec3 sa = o.sigma_attitude_rad / kRadPerArcsec, sr = o.sigma_rate_rad_s / kRadPerArcsec;
  const char* axes = "XYZ";
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(v[std::string("ORIENTD_ACCURACY.SigmaAtt") + axes[a]], sa[a], 0.05 + 1e-9) << axes[a];
    EXPECT_NEAR(v[std::string("ORIENTD_ACCURACY.SigmaRate") + axes[a]], sr[a], 0.05 + 1e-9) << axes[a];
  }
  for (const auto& [id, m] : dbc)
    if (id < 0x187) {
      EXPECT_EQ(v[m.name + ".Counter"], v["ORIENTD_TIME.Counter"]) << m.name;
    }
  // 12 + 6 signals above + 7 counters + the CRC: every signal of the DBC was decoded.
  std::size_t n = 0;
  for (const auto& [id, m] : dbc)
    if (id < 0x187) n += m.signals.size();
  EXPECT_EQ(n, 26u);
  EXPECT_TRUE(decode_output(frames, OutputCodecConfig{0x180, false})) << "the codec rejects the set";
}

}  // namespace

TEST(Dbc, DescribesEveryFrameOfTheOutputSetAndTheInputs) {
  const auto dbc = load_dbc(std::string(ORIENTD_SOURCE_DIR) + "/docs/orientd.dbc");
  ASSERT_EQ(dbc.size(), 26u);
  for (std::uint32_t id = 0x180; id < 0x187; ++id) EXPECT_TRUE(dbc.count(id)) << std::hex << id;
  EXPECT_TRUE(dbc.count(0x190));
  EXPECT_TRUE(dbc.count(0x191));
  for (std::uint32_t id = 0x1B0; id < 0x1B9; ++id) EXPECT_TRUE(dbc.count(id)) << std::hex << id;  // housekeeping
  for (std::uint32_t id = 0x1A0; id < 0x1A8; ++id) EXPECT_TRUE(dbc.count(id)) << std::hex << id;  // trackers
}

// Factors and offsets in plain decimal: at least one common third-party DBC parser silently
// drops a signal whose factor is written in exponent notation (1.49E-008), so none may be.
TEST(Dbc, FactorsAndOffsetsArePlainDecimals) {
  std::ifstream in(std::string(ORIENTD_SOURCE_DIR) + "/docs/orientd.dbc");
  ASSERT_TRUE(in);
  // [-]digits[.digits] (std::regex is avoided: GCC 12 warns inside it under ASan).
  const auto plain = [](const std::string& v) {
    std::size_t i = v.size() > 0 && v[0] == '-' ? 1 : 0;
    const std::size_t first_digit = i;
    while (i < v.size() && std::isdigit(static_cast<unsigned char>(v[i]))) ++i;
    if (i == first_digit) return false;
    if (i == v.size()) return true;
    if (v[i++] != '.' || i == v.size()) return false;
    while (i < v.size() && std::isdigit(static_cast<unsigned char>(v[i]))) ++i;
    return i == v.size();
  };
  std::string line;
  int signals = 0;
  for (int n = 1; std::getline(in, line); ++n) {
    const auto sg = line.find_first_not_of(' ');
    if (sg == std::string::npos || line.compare(sg, 4, "SG_ ") != 0) continue;  // signal lines only, not CM_ SG_
    const auto open = line.find('(', sg), comma = line.find(',', open), close = line.find(')', comma);
    ASSERT_TRUE(open != std::string::npos && comma != std::string::npos && close != std::string::npos) << "line " << n;
    ++signals;
    const std::string factor = line.substr(open + 1, comma - open - 1), offset = line.substr(comma + 1, close - comma - 1);
    EXPECT_TRUE(plain(factor)) << "line " << n << ": factor " << factor;
    EXPECT_TRUE(plain(offset)) << "line " << n << ": offset " << offset;
  }
  EXPECT_GT(signals, 50);
}

// Every signal of `frames` by "MESSAGE.Signal" (multiplexed signals only under their value).
std::map<std::string, double> decode_all(const Dbc& dbc, const std::vector<CanFrame>& frames) {
  std::map<std::string, double> v;
  for (const CanFrame& f : frames) {
    if (!dbc.count(f.id)) ADD_FAILURE() << "frame " << std::hex << f.id << " not in the DBC";
    decode_frame(dbc, f, v);
  }
  return v;
}

TEST(Dbc, DecodesTheHousekeepingSet) {
  const auto dbc = load_dbc(std::string(ORIENTD_SOURCE_DIR) + "/docs/orientd.dbc");
  HousekeepingValues h;
  h.health = kHealthOk | kHealthTimeSynced;
  h.mode = 1;
  h.uptime_s = 86400 * 40 + 7;
  h.last_source = 1;
  h.tracker_state = {TrackerState::kValid, TrackerState::kFlaggedInvalid};
  h.tracker_age_ds = {3, 17};
  h.window = 42;
  h.lambda_updates = 1000;
  h.missed_edges = 1, h.deadline_misses = 2, h.ring_drops = 3, h.trigger_timeouts = 4;
  h.tracker_frames_rejected = 5, h.tracker_results_rejected = 6, h.can_rx_rejected = 7, h.can_tx_failures = 8;
  h.sensor[0] = {-12.34, 1500, 20, 7};
  h.sensor[1] = {0.5, -250, 63, 0};
  h.sensor[2] = {3.21, 99, 1, 2};
  h.lambda_rotvec_arcsec = {-1.5, 2.5, 30.1};
  const HousekeepingFrames fr = encode_housekeeping(h, 77, 0x1B0, false);
  std::vector<CanFrame> frames;
  for (std::size_t i = 0; i < fr.count; ++i) {
    CanFrame f;
    ASSERT_TRUE(parse_can_text(to_can_text(fr.frames[i]), f));
    frames.push_back(f);
  }
  auto v = decode_all(dbc, frames);
  EXPECT_EQ(v["ORIENTD_HK_STATUS.Counter"], 77);
  EXPECT_EQ(v["ORIENTD_HK_STATUS.Health"], 9);
  EXPECT_EQ(v["ORIENTD_HK_STATUS.Mode"], 1);
  EXPECT_EQ(v["ORIENTD_HK_STATUS.Uptime"], 86400.0 * 40 + 7);
  EXPECT_EQ(v["ORIENTD_HK_STATUS.LastSource"], 1);
  EXPECT_EQ(v["ORIENTD_HK_TRACKERS.Tracker1State"], 1);
  EXPECT_NEAR(v["ORIENTD_HK_TRACKERS.Tracker1Age"], 0.3, 1e-9);
  EXPECT_EQ(v["ORIENTD_HK_TRACKERS.Tracker2State"], 2);
  EXPECT_NEAR(v["ORIENTD_HK_TRACKERS.Tracker2Age"], 1.7, 1e-9);
  EXPECT_EQ(v["ORIENTD_HK_TRACKERS.Window"], 42);
  EXPECT_EQ(v["ORIENTD_HK_TRACKERS.LambdaUpdates"], 1000);
  EXPECT_EQ(v["ORIENTD_HK_COUNTERS1.MissedEdges"], 1);
  EXPECT_EQ(v["ORIENTD_HK_COUNTERS1.DeadlineMisses"], 2);
  EXPECT_EQ(v["ORIENTD_HK_COUNTERS1.RingDrops"], 3);
  EXPECT_EQ(v["ORIENTD_HK_COUNTERS1.TriggerTimeouts"], 4);
  EXPECT_EQ(v["ORIENTD_HK_COUNTERS2.TrackerFramesRejected"], 5);
  EXPECT_EQ(v["ORIENTD_HK_COUNTERS2.TrackerResultsRejected"], 6);
  EXPECT_EQ(v["ORIENTD_HK_COUNTERS2.CanRxRejected"], 7);
  EXPECT_EQ(v["ORIENTD_HK_COUNTERS2.CanTxFailures"], 8);
  for (int k = 0; k < 3; ++k) {
    const std::string m = "ORIENTD_HK_SENSOR" + std::to_string(k + 1) + ".";
    const auto& c = h.sensor[static_cast<std::size_t>(k)];
    EXPECT_NEAR(v[m + "OffsetCorrection"], c.offset_arcsec_s, 0.005 + 1e-9) << m;
    EXPECT_NEAR(v[m + "ScaleCorrection"], c.scale_ppm, 0.5) << m;
    EXPECT_EQ(v[m + "OffsetUpdates"], c.offset_updates) << m;
    EXPECT_EQ(v[m + "ScaleUpdates"], c.scale_updates) << m;
  }
  EXPECT_NEAR(v["ORIENTD_HK_LAMBDA.LambdaX"], -1.5, 1e-9);
  EXPECT_NEAR(v["ORIENTD_HK_LAMBDA.LambdaY"], 2.5, 1e-9);
  EXPECT_NEAR(v["ORIENTD_HK_LAMBDA.LambdaZ"], 30.1, 1e-9);
  EXPECT_EQ(v["ORIENTD_HK_CRC.Crc"], static_cast<double>(frames[8].data[1] | (frames[8].data[2] << 8)));
  std::size_t n = 0;
  for (const auto& [id, m] : dbc)
    if (id >= 0x1B0 && id < 0x1B9) n += m.signals.size();
  EXPECT_EQ(n, v.size());  // every housekeeping signal of the DBC was decoded above
  EXPECT_EQ(n, 43u);
}

TEST(Dbc, DecodesTrackerFrames) {
  const auto dbc = load_dbc(std::string(ORIENTD_SOURCE_DIR) + "/docs/orientd.dbc");
  for (int t = 1; t <= 2; ++t) {
    const TrackerMessage m = sample_tracker_message(t);
    const Quat q(m.q[0], m.q[1], m.q[2], m.q[3]);
    const auto fr = encode_tracker_can(m, t == 1 ? 0x1A0 : 0x1A4);
    auto v = decode_all(dbc, {fr.begin(), fr.end()});
    const std::string p = "TRK" + std::to_string(t) + "_";
    EXPECT_EQ(v[p + "EXPOSURE.Counter"], 200);
    EXPECT_EQ(v[p + "EXPOSURE.ExposureTime"], static_cast<double>(m.t_exposure_tracker_ns));
    EXPECT_NEAR(v[p + "Q01.Q0"], q.w(), kTrackerCanQuatLsb);
    EXPECT_NEAR(v[p + "Q01.Q1"], q.x(), kTrackerCanQuatLsb);
    EXPECT_NEAR(v[p + "Q23.Q2"], q.y(), kTrackerCanQuatLsb);
    EXPECT_NEAR(v[p + "Q23.Q3"], q.z(), kTrackerCanQuatLsb);
    EXPECT_EQ(v[p + "STATUS.Status"], 1);
    EXPECT_EQ(v[p + "STATUS.Stars"], 31);
    EXPECT_EQ(v[p + "STATUS.TrackerId"], t);
    EXPECT_EQ(v[p + "STATUS.Crc"], static_cast<double>(fr[3].data[6] | (fr[3].data[7] << 8)));
    EXPECT_EQ(v.size(), 13u);  // every signal of the four frames
  }
}

// The flight computer's frames: what the codec encodes, the DBC decodes to the same values.
TEST(Dbc, DecodesCommandsAndTimeSync) {
  auto dbc = load_dbc(std::string(ORIENTD_SOURCE_DIR) + "/docs/orientd.dbc");
  auto values = [&](const CanFrame& f) {
    std::map<std::string, double> v;
    for (const auto& s : dbc.at(f.id).signals) v[s.name] = decode_signal(f, s);
    return v;
  };
  const InputCodecConfig cfg;
  auto c = values(encode_command({17, CommandCode::kLambdaXY, {-1234, 567}}, cfg));
  EXPECT_EQ(c["Counter"], 17);
  EXPECT_EQ(c["Command"], 2);
  EXPECT_NEAR(c["LambdaX"], -123.4, 1e-9);
  EXPECT_NEAR(c["LambdaY"], 56.7, 1e-9);
  auto z = values(encode_command({18, CommandCode::kLambdaZApply, {-42, 0}}, cfg));
  EXPECT_EQ(z["Command"], 3);
  EXPECT_NEAR(z["LambdaZ"], -4.2, 1e-9);
  Command mode{19, CommandCode::kSelectMode, {}};
  mode.mode = TrackerMode::kTracker2Only;
  auto md = values(encode_command(mode, cfg));
  EXPECT_EQ(md["Command"], 4);
  EXPECT_EQ(md["Mode"], 2);
  // The multiplexed signals: each under the command value that carries it.
  for (const auto& sig : dbc.at(0x190).signals)
    if (sig.name == "LambdaX" || sig.name == "LambdaY") EXPECT_EQ(sig.mux, 2);
    else if (sig.name == "LambdaZ") EXPECT_EQ(sig.mux, 3);
    else if (sig.name == "Mode") EXPECT_EQ(sig.mux, 4);
    else EXPECT_EQ(sig.mux, -1) << sig.name;
  auto t = values(encode_time_sync({3, 1099511627775ull}, cfg));
  EXPECT_EQ(t["Counter"], 3);
  EXPECT_EQ(t["FcTime"], 1099511627775.0);
  const CanFrame r = encode_command({1, CommandCode::kResetCalibration, {}}, cfg);
  EXPECT_EQ(values(r)["Crc"], static_cast<double>(r.data[6] | (r.data[7] << 8)));
}

TEST(Dbc, DecodesFreshEncodingsThroughTheTextFormat) {
  const auto dbc = load_dbc(std::string(ORIENTD_SOURCE_DIR) + "/docs/orientd.dbc");
  for (int k = 0; k < 8; ++k) {
    const EstimatorOutput o = make_output(k);
    const OutputFrames fr = encode_output(o, static_cast<std::uint8_t>(250 + k), OutputCodecConfig{0x180, false});
    std::vector<CanFrame> frames;
    for (std::size_t i = 0; i < fr.count; ++i) {
      CanFrame f;
      ASSERT_TRUE(parse_can_text(to_can_text(fr.frames[i]), f));
      frames.push_back(f);
    }
    check_set(dbc, frames, o);
  }
}

// The frames of a capture in candump -L text ("(time) iface ID#DATA"), in order.
std::vector<CanFrame> read_capture(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in) << path;
  std::vector<CanFrame> frames;
  std::string ts, iface, text;
  while (in >> ts >> iface >> text) {
    CanFrame f;
    EXPECT_TRUE(parse_can_text(text, f)) << text;
    frames.push_back(f);
  }
  return frames;
}

// tests/io/vectors/output_sets_vcan0.log: twelve consecutive output sets, and the housekeeping
// sets between them, that the daemon sent on a real vcan0 (Debian's kernel under QEMU:
// tests/vm/can_output_test.sh prints them from its candump capture), not frames this test's
// encoder wrote. Each output set decodes with the codec (counter, CRC, layout) and, signal by
// signal, to the same values with the DBC; every other frame is one the DBC describes.
TEST(Dbc, DecodesACaptureFromARealVcan0) {
  const auto dbc = load_dbc(std::string(ORIENTD_SOURCE_DIR) + "/docs/orientd.dbc");
  std::vector<CanFrame> frames, others;
  for (const CanFrame& f : read_capture(std::string(ORIENTD_SOURCE_DIR) + "/tests/io/vectors/output_sets_vcan0.log"))
    (f.id >= 0x180 && f.id < 0x187 ? frames : others).push_back(f);
  ASSERT_EQ(frames.size(), 84u);
  EXPECT_FALSE(others.empty()) << "no housekeeping set in the capture";
  std::map<std::string, double> hk;
  for (const CanFrame& f : others) {
    ASSERT_TRUE(dbc.count(f.id)) << "frame 0x" << std::hex << f.id << " of the capture is not in the DBC";
    decode_frame(dbc, f, hk);
  }
  EXPECT_EQ(hk["ORIENTD_HK_STATUS.Health"], 1);  // healthy, on the simulated sensors
  int sources = 0;
  std::optional<DecodedOutput> prev;
  for (std::size_t k = 0; k < 12; ++k) {
    const std::vector<CanFrame> set(frames.begin() + static_cast<std::ptrdiff_t>(7 * k),
                                    frames.begin() + static_cast<std::ptrdiff_t>(7 * k + 7));
    const auto d = decode_output(set, OutputCodecConfig{0x180, false});
    ASSERT_TRUE(d) << "set " << k << " of the capture does not decode";
    if (prev) {
      EXPECT_EQ(static_cast<std::uint8_t>(prev->counter + 1), d->counter) << "set " << k;
      EXPECT_EQ((d->output.t - prev->output.t).ns(), 100000000) << "set " << k;
    }
    prev = d;
    sources += d->output.source != OutputSource::kNone;
    check_set(dbc, set, d->output);
  }
  EXPECT_EQ(sources, 12) << "the capture should hold sets with an estimate, not start-up ones";
}
