// docs/orientd.dbc read a second time by tests/io/dbc_mini_reader.hpp, a minimal reader written
// from the DBC grammar with no code shared with io/dbc.cpp: the file must parse under both, both
// must see the same layout, and every frame the daemon sends or reads must decode to the same
// value of every signal under both, and to the values that went into the encoders. A syntax that
// only one reader accepts (an exponent in a factor, a missing unit, a stray token) fails here.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>

#include "io/can_frame.hpp"
#include "io/command_codec.hpp"
#include "io/dbc.hpp"
#include "io/housekeeping_codec.hpp"
#include "io/output_codec.hpp"
#include "io/tracker_can.hpp"
#include "tests/io/dbc_mini_reader.hpp"
#include "tests/io/sample_tracker_message.hpp"

using namespace orientd;
using namespace orientd::io;

namespace {

const std::string kDbc = std::string(ORIENTD_SOURCE_DIR) + "/docs/orientd.dbc";

std::map<std::uint32_t, mini_dbc::Message> read_mini(const std::string& path) {
  std::map<std::uint32_t, mini_dbc::Message> m;
  std::string why;
  EXPECT_TRUE(mini_dbc::read(path, m, why)) << why;
  return m;
}

// Every signal of a frame by "MESSAGE.Signal", multiplexed signals only under their switch value.
void decode_mini(const std::map<std::uint32_t, mini_dbc::Message>& dbc, const CanFrame& f, std::map<std::string, double>& out) {
  const auto it = dbc.find(f.id);
  ASSERT_NE(it, dbc.end()) << "frame 0x" << std::hex << f.id << " not in the DBC (second reader)";
  std::int64_t sw = -1;
  for (const auto& s : it->second.signals)
    if (s.mux == -2) sw = mini_dbc::raw(f.data.data(), s);
  for (const auto& s : it->second.signals)
    if (s.mux < 0 || s.mux == sw) out[it->second.name + "." + s.name] = mini_dbc::physical(f.data.data(), s);
}

// Every frame kind the daemon sends or reads, from the codecs.
std::vector<CanFrame> every_frame_kind() {
  std::vector<CanFrame> frames;
  for (int k = 0; k < 4; ++k) {
    EstimatorOutput o;
    o.t = Timestamp::from_ns(7829502000000 + 100000000LL * k);
    o.q_inertial_from_body = exp_rotvec(Vec3(0.3 * k - 1.0, 0.7, -0.2 * k).normalized() * (0.4 * k + 0.1));
    o.omega_body_rad_s = Vec3(0.026 - 0.01 * k, -1.2e-4 * k, 3.0e-3);
    o.source = static_cast<OutputSource>(k % 4);
    o.window = 4 + k;
    o.flags = 0x5Au >> k;
    o.epoch_age = Duration::from_ms(1100 + 100 * k);
    o.sigma_attitude_rad = Vec3(1.2 + k, 0.3 * k, 40.0 - k) * kRadPerArcsec;
    o.sigma_rate_rad_s = Vec3(0.5 + 0.1 * k, 20.0, 3.3 * k) * kRadPerArcsec;
    const OutputFrames fr = encode_output(o, static_cast<std::uint8_t>(250 + k), OutputCodecConfig{0x180, false});
    frames.insert(frames.end(), fr.frames.begin(), fr.frames.begin() + static_cast<std::ptrdiff_t>(fr.count));
  }
  HousekeepingValues h;
  h.health = kHealthOk | kHealthTimeSynced;
  h.mode = 2;
  h.uptime_s = 86400 * 40 + 7;
  h.tracker_state = {TrackerState::kValid, TrackerState::kFlaggedInvalid};
  h.tracker_age_ds = {3, 17};
  h.window = 42;
  h.lambda_updates = 1000;
  h.missed_edges = 1, h.deadline_misses = 2, h.ring_drops = 3, h.trigger_timeouts = 4;
  h.sensor[0] = {-12.34, 1500, 20, 7};
  h.sensor[2] = {3.21, 99, 1, 2};
  h.lambda_rotvec_arcsec = {-1.5, 2.5, 30.1};
  const HousekeepingFrames hk = encode_housekeeping(h, 77, 0x1B0, false);
  frames.insert(frames.end(), hk.frames.begin(), hk.frames.begin() + static_cast<std::ptrdiff_t>(hk.count));
  const InputCodecConfig cfg;
  frames.push_back(encode_command({17, CommandCode::kLambdaXY, {-1234, 567}}, cfg));
  frames.push_back(encode_command({18, CommandCode::kLambdaZApply, {-42, 0}}, cfg));
  Command mode{19, CommandCode::kSelectMode, {}};
  mode.mode = TrackerMode::kTracker2Only;
  frames.push_back(encode_command(mode, cfg));
  frames.push_back(encode_command({20, CommandCode::kResetCalibration, {}}, cfg));
  frames.push_back(encode_time_sync({3, 1099511627775ull}, cfg));
  for (int t = 1; t <= 2; ++t) {
    const auto fr = encode_tracker_can(sample_tracker_message(t), t == 1 ? 0x1A0 : 0x1A4);
    frames.insert(frames.end(), fr.begin(), fr.end());
  }
  // And the sets the daemon sent on a real vcan0 (tests/io/dbc_decode_test.cpp says where from).
  std::ifstream in(std::string(ORIENTD_SOURCE_DIR) + "/tests/io/vectors/output_sets_vcan0.log");
  std::string ts, iface, text;
  while (in >> ts >> iface >> text) {
    CanFrame f;
    if (parse_can_text(text, f)) frames.push_back(f);
  }
  return frames;
}

}  // namespace

TEST(DbcSecondReader, ReadsTheShippedFileWithTheSameLayout) {
  const auto mini = read_mini(kDbc);
  Dbc first;
  ASSERT_TRUE(load_dbc(kDbc, first).ok());
  ASSERT_EQ(mini.size(), first.size());
  std::size_t signals = 0;
  for (const auto& [id, m] : first) {
    ASSERT_TRUE(mini.count(id)) << std::hex << id;
    const auto& n = mini.at(id);
    EXPECT_EQ(n.name, m.name);
    ASSERT_EQ(n.signals.size(), m.signals.size()) << m.name;
    for (std::size_t i = 0; i < m.signals.size(); ++i) {
      const auto& a = m.signals[i];
      const auto& b = n.signals[i];
      EXPECT_EQ(b.name, a.name) << m.name;
      EXPECT_EQ(b.start, a.start) << m.name << "." << a.name;
      EXPECT_EQ(b.length, a.length) << m.name << "." << a.name;
      EXPECT_EQ(b.is_signed, a.is_signed) << m.name << "." << a.name;
      EXPECT_EQ(b.factor, a.factor) << m.name << "." << a.name;  // the same decimal text, the same double
      EXPECT_EQ(b.offset, a.offset) << m.name << "." << a.name;
      ++signals;
    }
  }
  EXPECT_GT(signals, 50u);
}

TEST(DbcSecondReader, BothReadersDecodeEveryFrameKindAlike) {
  const auto mini = read_mini(kDbc);
  Dbc first;
  ASSERT_TRUE(load_dbc(kDbc, first).ok());
  std::map<std::uint32_t, int> seen;
  for (const CanFrame& f : every_frame_kind()) {
    std::map<std::string, double> a, b;
    decode_frame(first, f, a);
    decode_mini(mini, f, b);
    EXPECT_EQ(a, b) << "frame 0x" << std::hex << f.id;
    ++seen[f.id];
  }
  // Every message of the file was exercised.
  for (const auto& [id, m] : mini) EXPECT_TRUE(seen.count(id)) << m.name << " never decoded";
}

// The output set through the second reader alone, against what went into the encoder.
TEST(DbcSecondReader, DecodesTheOutputSetToItsInputs) {
  const auto mini = read_mini(kDbc);
  EstimatorOutput o;
  o.t = Timestamp::from_ns(1'234'567'891'234'000);
  o.q_inertial_from_body = exp_rotvec(Vec3(0.2, -0.9, 0.5));
  if (o.q_inertial_from_body.w() < 0) o.q_inertial_from_body.coeffs() *= -1.0;
  o.omega_body_rad_s = Vec3(0.0261, -0.0007, 0.0123);
  o.source = OutputSource::kPredict;
  o.window = 17;
  o.flags = 0x1F;
  o.epoch_age = Duration::from_ms(1300);
  o.sigma_attitude_rad = Vec3(1.3, 2.0, 7.7) * kRadPerArcsec;
  o.sigma_rate_rad_s = Vec3(0.6, 0.5, 51.1) * kRadPerArcsec;
  const OutputFrames fr = encode_output(o, 9, OutputCodecConfig{0x180, false});
  std::map<std::string, double> v;
  for (std::size_t i = 0; i < fr.count; ++i) decode_mini(mini, fr.frames[i], v);
  EXPECT_EQ(v["ORIENTD_TIME.TimeTag"], 1234567891234.0);  // µs
  EXPECT_EQ(v["ORIENTD_TIME.Counter"], 9);
  const double q_lsb = 1.0 / 67108864.0;
  EXPECT_NEAR(v["ORIENTD_Q01.Q0"], o.q_inertial_from_body.w(), q_lsb);
  EXPECT_NEAR(v["ORIENTD_Q01.Q1"], o.q_inertial_from_body.x(), q_lsb);
  EXPECT_NEAR(v["ORIENTD_Q23.Q2"], o.q_inertial_from_body.y(), q_lsb);
  EXPECT_NEAR(v["ORIENTD_Q23.Q3"], o.q_inertial_from_body.z(), q_lsb);
  const Vec3 w = o.omega_body_rad_s / kRadPerArcsec;
  EXPECT_NEAR(v["ORIENTD_RATE_XY.OmegaX"], w.x(), 0.005);
  EXPECT_NEAR(v["ORIENTD_RATE_XY.OmegaY"], w.y(), 0.005);
  EXPECT_NEAR(v["ORIENTD_RATE_Z_STATUS.OmegaZ"], w.z(), 0.005);
  EXPECT_EQ(v["ORIENTD_RATE_Z_STATUS.Source"], 1);
  EXPECT_EQ(v["ORIENTD_RATE_Z_STATUS.Window"], 17);
  EXPECT_EQ(v["ORIENTD_RATE_Z_STATUS.Flags"], 0x1F);
  EXPECT_NEAR(v["ORIENTD_RATE_Z_STATUS.EpochAge"], 1.3, 1e-9);
  EXPECT_NEAR(v["ORIENTD_ACCURACY.SigmaAttX"], 1.3, 1e-9);
  EXPECT_NEAR(v["ORIENTD_ACCURACY.SigmaAttY"], 2.0, 1e-9);
  EXPECT_NEAR(v["ORIENTD_ACCURACY.SigmaAttZ"], 7.7, 1e-9);
  EXPECT_NEAR(v["ORIENTD_ACCURACY.SigmaRateX"], 0.6, 1e-9);
  EXPECT_NEAR(v["ORIENTD_ACCURACY.SigmaRateY"], 0.5, 1e-9);
  EXPECT_NEAR(v["ORIENTD_ACCURACY.SigmaRateZ"], 51.1, 1e-9);
}

// The second reader is strict where third-party readers differ: each broken variant of the
// shipped file is refused with the line named.
TEST(DbcSecondReader, RefusesWhatSomeReadersDrop) {
  std::ifstream in(kDbc);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string good = " SG_ Q0 : 8|28@1- (0.00000001490116119384765625,0) [-2|2] \"\" FC";
  ASSERT_NE(text.find(good), std::string::npos);
  const std::string dir = ::testing::TempDir();
  const struct {
    const char* name;
    std::string line;
    const char* why;
  } broken[] = {
      {"exponent factor", " SG_ Q0 : 8|28@1- (1.490116119384765625E-008,0) [-2|2] \"\" FC", "plain decimals"},
      {"no unit", " SG_ Q0 : 8|28@1- (0.00000001490116119384765625,0) [-2|2] FC", "quoted unit"},
      {"Motorola order", " SG_ Q0 : 8|28@0- (0.00000001490116119384765625,0) [-2|2] \"\" FC", "Intel byte order"},
      {"beyond the frame", " SG_ Q0 : 40|28@1- (0.00000001490116119384765625,0) [-2|2] \"\" FC", "outside 8 bytes"},
      {"stray token", " SG_ Q0 : 8|28@1- (0.00000001490116119384765625,0) [-2|2] \"\" FC ;", "after the receivers"},
  };
  for (const auto& b : broken) {
    std::string t = text;
    t.replace(t.find(good), good.size(), b.line);
    const std::string path = dir + "/broken.dbc";
    std::ofstream(path) << t;
    std::map<std::uint32_t, mini_dbc::Message> m;
    std::string why;
    EXPECT_FALSE(mini_dbc::read(path, m, why)) << b.name;
    EXPECT_NE(why.find("line 19: "), std::string::npos) << b.name << ": " << why;
    EXPECT_NE(why.find(b.why), std::string::npos) << b.name << ": " << why;
    std::filesystem::remove(path);
  }
}
