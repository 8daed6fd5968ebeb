// Persistent calibration: round trip; every kind of damaged or foreign file is rejected with a
// reason (never a crash); and a writer killed at random points always leaves either the old or
// the new state on disk.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>

#include "daemon/services/state_file.hpp"
#include "temp_files.hpp"

using namespace orientd;
using orientd::test::first_line;
using orientd::test::temp_dir;

namespace {

PersistentState sample_state(std::uint32_t n) {
  EstimatorConfig cfg;
  PersistentState s;
  for (int i = 0; i < 3; ++i) {
    s.calibration.params.scale_per_rad_s[i] = cfg.gyro.sensors[i].scale_per_rad_s * (1.0 + 0.001 * (i + 1));
    s.calibration.params.offset[i] = cfg.gyro.sensors[i].offset + 0.25 * (i + 1);
  }
  s.calibration.offset_updates = {n, n + 1, n + 2};
  s.calibration.scale_updates = {3, 2, 1};
  s.calibration.rate_noise.variance_ratio = {1.4375, 0.96875, 2.25};
  s.calibration.rate_noise.measured_s = 612.5;
  s.lambda = (cfg.fusion.lambda_ground * exp_rotvec(Vec3(1e-5, -2e-5, 3e-6))).normalized();
  return s;
}

// `text` with its checksum line made right again after an edit.
std::string with_crc(const std::string& text) {
  const auto crc_at = text.rfind("crc32 ");
  char line[32];
  std::snprintf(line, sizeof line, "crc32 %08x\n", crc32_ieee(text.substr(0, crc_at)));
  return text.substr(0, crc_at) + line;
}

}  // namespace

TEST(StateFile, Crc32CheckValue) { EXPECT_EQ(crc32_ieee("123456789"), 0xCBF43926u); }

TEST(StateFile, RoundTripsExactly) {
  const EstimatorConfig cfg;
  const PersistentState s = sample_state(7);
  const std::string text = encode_state(s, ground_fingerprint(cfg));
  PersistentState back;
  const Status decoded = decode_state(text, cfg, back);
  ASSERT_TRUE(decoded.ok()) << decoded.message();
  EXPECT_EQ(back.calibration.params.scale_per_rad_s, s.calibration.params.scale_per_rad_s);
  EXPECT_EQ(back.calibration.params.offset, s.calibration.params.offset);
  EXPECT_EQ(back.calibration.offset_updates, s.calibration.offset_updates);
  EXPECT_EQ(back.calibration.scale_updates, s.calibration.scale_updates);
  EXPECT_EQ(back.lambda.coeffs(), s.lambda.coeffs());
  EXPECT_EQ(back.calibration.rate_noise.variance_ratio, s.calibration.rate_noise.variance_ratio);
  EXPECT_EQ(back.calibration.rate_noise.measured_s, s.calibration.rate_noise.measured_s);
}

// A state saved by the version before the rate sensors' noise was kept (format 1, no rate_noise
// line) survives the upgrade, as "no noise measured"; format 2 without the line is damaged.
TEST(StateFile, ReadsVersionOneAsNoNoiseMeasured) {
  const EstimatorConfig cfg;
  const std::string v2 = encode_state(sample_state(3), ground_fingerprint(cfg));
  std::string v1 = v2;
  v1.replace(v1.find("state 2"), 7, "state 1");
  v1.erase(v1.find("rate_noise "), v1.find('\n', v1.find("rate_noise ")) - v1.find("rate_noise ") + 1);
  PersistentState back;
  const Status decoded = decode_state(with_crc(v1), cfg, back);
  ASSERT_TRUE(decoded.ok()) << decoded.message();
  EXPECT_EQ(back.calibration.params.offset, sample_state(3).calibration.params.offset);
  EXPECT_EQ(back.calibration.rate_noise.measured_s, 0.0);
  EXPECT_EQ(back.calibration.rate_noise.variance_ratio, (std::array<double, 3>{1.0, 1.0, 1.0}));
  std::string v2_without = v1;
  v2_without.replace(v2_without.find("state 1"), 7, "state 2");
  EXPECT_EQ(decode_state(with_crc(v2_without), cfg, back).message(), "a key is missing");
  // And a version-1 file with the new line is not one version 1 ever wrote.
  EXPECT_FALSE(decode_state(with_crc(v2.substr(0, v2.find("state 2")) + "state 1" + v2.substr(v2.find("state 2") + 7)), cfg, back).ok());
}

// The noise figures are checked like the calibration's: a ratio that is not a positive figure up
// to 100, or seconds that are negative, refuse the file with the reason; "nan" and "inf" are not
// figures the reader parses at all.
TEST(StateFile, RejectsImplausibleNoiseFigures) {
  const EstimatorConfig cfg;
  PersistentState out;
  auto decode_with = [&](double ratio, double seconds) {
    PersistentState s = sample_state(1);
    s.calibration.rate_noise.variance_ratio[1] = ratio;
    s.calibration.rate_noise.measured_s = seconds;
    return decode_state(encode_state(s, ground_fingerprint(cfg)), cfg, out);
  };
  for (const double bad : {0.0, -1.0, 101.0}) {
    const std::string err = decode_with(bad, 10.0).message();
    EXPECT_NE(err.find("noise ratio of sensor 2"), std::string::npos) << bad << ": " << err;
  }
  EXPECT_NE(decode_with(1.0, -1.0).message().find("seconds behind"), std::string::npos);
  for (const double bad : {std::nan(""), HUGE_VAL}) {
    EXPECT_EQ(decode_with(bad, 10.0).message(), "malformed value of 'rate_noise'") << bad;
    EXPECT_EQ(decode_with(1.0, bad).message(), "malformed value of 'rate_noise'") << bad;
  }
  EXPECT_TRUE(decode_with(100.0, 0.0).ok());
}

TEST(StateFile, RejectsDamagedAndForeignFilesWithAReason) {
  const EstimatorConfig cfg;
  const std::string good = encode_state(sample_state(1), ground_fingerprint(cfg));
  PersistentState out;
  // Every truncation and every single flipped bit.
  for (std::size_t n = 0; n < good.size(); ++n) EXPECT_FALSE(decode_state(good.substr(0, n), cfg, out).ok()) << n;
  for (std::size_t i = 0; i < good.size(); ++i)
    for (int bit = 0; bit < 8; ++bit) {
      std::string bad = good;
      bad[i] = static_cast<char>(bad[i] ^ (1 << bit));
      const Status s = decode_state(bad, cfg, out);
      EXPECT_FALSE(s.ok()) << "byte " << i << " bit " << bit;
      EXPECT_FALSE(s.message().empty());
    }
  // Well-formed but foreign: other ground values, implausible values, another version.
  EstimatorConfig other = cfg;
  other.gyro.sensors[1].offset += 1.0;
  std::string err = decode_state(good, other, out).message();
  EXPECT_NE(err.find("other ground values"), std::string::npos) << err;
  PersistentState far = sample_state(1);
  far.calibration.params.scale_per_rad_s[2] *= 1.5;
  err = decode_state(encode_state(far, ground_fingerprint(cfg)), cfg, out).message();
  EXPECT_NE(err.find("10 %"), std::string::npos) << err;
  std::string v3 = good;
  v3.replace(v3.find("state 2"), 7, "state 3");
  err = decode_state(with_crc(v3), cfg, out).message();
  EXPECT_NE(err.find("version 3"), std::string::npos) << err;
  for (const char* garbage : {"", "\x7f" "ELF\x02\x01", "crc32 00000000\n", "orientd-state 1\ncrc32 zzzz\n"})
    EXPECT_FALSE(decode_state(garbage, cfg, out).ok());
}

TEST(StateFile, MissingFileIsNotAnError) {
  PersistentState out;
  std::string err;
  EXPECT_EQ(load_state(temp_dir("state_missing") + "/none.state", EstimatorConfig{}, out, err), StateLoad::kMissing);
}

// A child saves states with increasing counters as fast as it can; once its first save is done
// it tells the parent, which kills it at a random moment up to three saves' time later (in the
// middle of a later save, or between two), 200 times. After each kill the file must load and
// hold a state this child wrote completely: the last one it finished (old) or the one it was
// writing (new), never a torn or empty file. The kill window is measured here, not fixed: under
// ASan on a loaded machine a save took over 3 ms and a fixed 0–3 ms window missed the later saves.
TEST(StateFile, KilledWriterLeavesOldOrNewState) {
  const EstimatorConfig cfg;
  const std::uint32_t ground = ground_fingerprint(cfg);
  const std::string path = temp_dir("state_kill") + "/calibration.state";
  std::string err;
  ASSERT_TRUE(save_state_atomic(path, sample_state(0), ground).ok());
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < 20; ++i) ASSERT_TRUE(save_state_atomic(path, sample_state(0), ground).ok());
  const auto save_us = std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::steady_clock::now() - t0).count() / 20;
  const int window_us = static_cast<int>(std::max<long long>(3000, 3 * save_us));
  std::mt19937 rng(12345);
  std::uint64_t saves_seen = 0;
  for (std::uint32_t round = 1; round <= 200; ++round) {
    int ready[2];
    ASSERT_EQ(pipe(ready), 0);
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      close(ready[0]);
      for (std::uint32_t i = 0;; ++i) {
        (void)save_state_atomic(path, sample_state(round * 100000 + i), ground);
        if (i == 0 && write(ready[1], "x", 1) != 1) _exit(1);
      }
    }
    close(ready[1]);
    char x = 0;
    ASSERT_EQ(read(ready[0], &x, 1), 1);
    close(ready[0]);
    usleep(static_cast<useconds_t>(std::uniform_int_distribution<int>(0, window_us)(rng)));
    kill(pid, SIGKILL);
    int status = 0;
    waitpid(pid, &status, 0);
    PersistentState got;
    ASSERT_EQ(load_state(path, cfg, got, err), StateLoad::kLoaded) << "round " << round << ": " << err;
    const std::uint32_t n = got.calibration.offset_updates[0];
    ASSERT_EQ(n / 100000, round) << "round " << round << ": counter " << n << " is not this writer's";
    saves_seen += n % 100000;
  }
  // The kills landed while the child was busy writing, not only after its first save (about 1.5
  // later saves per round are expected; a machine that slows down fivefold mid-test still gives 60).
  std::printf("one save %lld us, kill window %d us: %llu later saves finished over 200 kills\n", static_cast<long long>(save_us),
              window_us, static_cast<unsigned long long>(saves_seen));
  EXPECT_GT(saves_seen, 40u) << "one save took " << save_us << " us; kill window " << window_us << " us";
}

// Hostile paths (no file clobbered, no hang): what is at the state path and its temporary
// is checked before it is read, replaced or written through.
TEST(StateFilePaths, NonRegularFilesAreRefusedAtOnceAndNeverReplaced) {
  const std::string d = temp_dir("state_paths");
  const EstimatorConfig cfg;
  PersistentState out;
  std::string err;
  const std::uint32_t ground = ground_fingerprint(cfg);

  // A directory: refused, not thrown; and not saved over.
  std::filesystem::create_directory(d + "/dir.state");
  EXPECT_EQ(load_state(d + "/dir.state", cfg, out, err), StateLoad::kUnreadable);
  EXPECT_NE(err.find("a directory"), std::string::npos) << err;
  EXPECT_FALSE(save_state_atomic(d + "/dir.state", sample_state(1), ground).ok());
  EXPECT_TRUE(std::filesystem::is_directory(d + "/dir.state"));

  // A FIFO with no writer: the open does not block (the test would hang), and it stays a FIFO.
  ASSERT_EQ(mkfifo((d + "/fifo.state").c_str(), 0600), 0);
  EXPECT_EQ(load_state(d + "/fifo.state", cfg, out, err), StateLoad::kUnreadable);
  EXPECT_NE(err.find("FIFO"), std::string::npos) << err;
  EXPECT_FALSE(save_state_atomic(d + "/fifo.state", sample_state(1), ground).ok());
  EXPECT_TRUE(std::filesystem::is_fifo(d + "/fifo.state"));

  // A device: refused without reading it (/dev/zero would never end).
  EXPECT_EQ(load_state("/dev/zero", cfg, out, err), StateLoad::kUnreadable);

  // A symlink to a file of someone else's: not followed on load, and not replaced on save.
  { std::ofstream(d + "/victim") << "precious\n"; }
  std::filesystem::create_symlink(d + "/victim", d + "/link.state");
  EXPECT_EQ(load_state(d + "/link.state", cfg, out, err), StateLoad::kUnreadable);
  EXPECT_FALSE(save_state_atomic(d + "/link.state", sample_state(1), ground).ok());
  EXPECT_EQ(first_line(d + "/victim"), "precious");
}

TEST(StateFilePaths, PlantedTemporarySymlinkIsRemovedNotFollowed) {
  const std::string d = temp_dir("state_tmp_link");
  const EstimatorConfig cfg;
  std::string err;
  { std::ofstream(d + "/victim") << "precious\n"; }
  std::filesystem::create_symlink(d + "/victim", d + "/cal.state.tmp");
  ASSERT_TRUE(save_state_atomic(d + "/cal.state", sample_state(4), ground_fingerprint(cfg)).ok());
  EXPECT_EQ(first_line(d + "/victim"), "precious");
  PersistentState out;
  EXPECT_EQ(load_state(d + "/cal.state", cfg, out, err), StateLoad::kLoaded) << err;
  EXPECT_FALSE(std::filesystem::exists(d + "/cal.state.tmp"));
}

TEST(StateFilePaths, RejectedFileIsKeptAsideAndOversizeIsRejectedUnread) {
  const std::string d = temp_dir("state_rejected");
  const EstimatorConfig cfg;
  PersistentState out;
  std::string err;
  const std::string path = d + "/cal.state";
  { std::ofstream(path) << "orientd-state 3\nfrom a newer version\n"; }
  ASSERT_EQ(load_state(path, cfg, out, err), StateLoad::kRejected);
  const Status set_aside = set_aside_rejected(path);
  ASSERT_TRUE(set_aside.ok()) << set_aside.message();
  const std::string aside = rejected_path(path);
  ASSERT_EQ(aside, path + ".rejected");
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_EQ(first_line(aside), "orientd-state 3");

  { std::ofstream(path) << std::string(static_cast<std::size_t>(kMaxStateBytes) + 1, 'x'); }
  EXPECT_EQ(load_state(path, cfg, out, err), StateLoad::kRejected);
  EXPECT_NE(err.find("bytes"), std::string::npos) << err;
}
