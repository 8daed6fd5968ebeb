#include "config/orientd_config.hpp"

#include <gtest/gtest.h>

#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <sstream>

using namespace orientd;

TEST(Config, DefaultsRoundTripThroughToml) {
  const OrientdConfig def;
  const auto text = to_toml(def);
  const auto r = load_config_text(text, "effective.toml");
  ASSERT_TRUE(r.ok()) << r.errors.front().format();
  EXPECT_EQ(to_toml(r.config), text);
}

// The effective config is written with the shortest decimal that loads back to the same value
// (check-config printed max_gap_s = 0.0050000000000000001 and duration_s = 30.000000000000004).
TEST(Config, EffectiveValuesAreShortestDecimals) {
  const auto r = load_config_text("[run]\nduration_s = 30.0\n[gyro]\nmax_gap_s = 0.005\n"
                                  "[fusion]\nlambda_ground_sigma_arcsec = 10.1\n[gyro.filter]\nlsq_sigma_arcsec_s = 28.7\n", "short.toml");
  ASSERT_TRUE(r.ok()) << r.errors.front().format();
  const std::string text = to_toml(r.config);
  EXPECT_NE(text.find("\nduration_s = 30.0 "), std::string::npos) << text;
  EXPECT_NE(text.find("\nmax_gap_s = 0.005 "), std::string::npos) << text;
  EXPECT_EQ(text.find("000000000"), std::string::npos) << "a value with float noise in:\n" << text;
  const auto again = load_config_text(text, "effective.toml");
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(to_toml(again.config), text);
}

TEST(Config, ShippedConfigsLoad) {
  for (const char* f : {"/config/default.toml", "/config/replay-example.toml", "/config/orientd.toml", "/config/hardware-example.toml"}) {
    const auto r = load_config_file(std::string(ORIENTD_SOURCE_DIR) + f);
    EXPECT_TRUE(r.ok()) << f << ": " << (r.ok() ? "" : r.errors.front().format());
  }
}

struct Broken {
  const char* text;
  const char* must_contain;  // position and key in the message
};

TEST(Config, BrokenConfigsNameLineAndKey) {
  const Broken cases[] = {
      {"[predictor]\norder = \"two\"\n", "bad.toml:2:9: predictor.order: expected an integer in [1, 2], got string"},
      {"[predictor]\norder = 3\n", "bad.toml:2:9: predictor.order"},
      {"[predictor]\nm0 = 4.5\n", "bad.toml:2:6: predictor.m0"},
      {"[predictor]\nordr = 1\n", "bad.toml:2:1: predictor.ordr: unknown key"},
      {"[predictr]\norder = 1\n", "bad.toml:1:2: predictr: unknown table"},
      {"[gyro.filter]\nwindow_s = -1\n", "bad.toml:2:12: gyro.filter.window_s: expected seconds in"},
      {"[tracker]\nsigma_arcsec = [2, 2]\n", "bad.toml:2:16: tracker.sigma_arcsec: expected an array of 3"},
      {"[fusion]\nlambda_ground = [1, 0, 0, 0.5]\n", "bad.toml:2:17: fusion.lambda_ground"},
      {"[gyro.sensor1]\naxis = [1, 1, 0]\n", "bad.toml:2:8: gyro.sensor1.axis"},
      {"[calibration]\nenabled = 1\n", "bad.toml:2:11: calibration.enabled: expected true or false"},
      {"[estimator]\nkind = \"ekf\"\n", "bad.toml:2:8: estimator.kind: expected one of: joint|kalman"},
      {"[predictor\norder = 1\n", "bad.toml:1:"},
      {"order = = 1\n", "bad.toml:1:"},
      {"[predictor]\nm0 = 30\nm_max = 20\n", "predictor.m0: must not exceed predictor.m_max"},
      {"[predictor]\nshortest_window = 20\n", "predictor.shortest_window: must be 0 (off) or more than predictor.order"},
      {"[predictor]\norder = 2\nshortest_window = 2\n", "predictor.shortest_window: must be 0 (off)"},
      {"[predictor]\nwindow_score_epochs = 1\n", "bad.toml:2:23: predictor.window_score_epochs"},
      {"[threads.output]\npolicy = \"fifo\"\npriority = 0\n", "threads.output.priority: must be 1..99"},
      {"[threads.acquisition]\npolicy = \"idle\"\n", "bad.toml:2:10: threads.acquisition.policy: expected one of: other|fifo|rr"},
      {"[threads.trackers]\npriority = 120\n", "bad.toml:2:12: threads.trackers.priority"},
      {"[run]\nduration_s = 0\n", "run.duration_s: the built-in simulator"},
      {"[run]\nduration_s = 1e-9\n", "bad.toml:2:14: run.duration_s: expected seconds in [0, 86400], got 1e-09 (below 1 µs)"},
      {"[run]\nduration_s = nan\n", "bad.toml:2:14: run.duration_s"},
      {"[run]\nduration_s = -5.0\n", "bad.toml:2:14: run.duration_s"},
      {"[status]\nsocket = \"/run/orientd/ssssssssssssssssssssssssssssssssssssssssssssssssssssssssssssssssssssssssssssssssssssssssssssssssssss\"\n", "status.socket: 113 bytes: a Unix socket path holds at most 107"},
      {"[status]\nsocket = \"/var/lib/orientd/cal.state\"\n[persist]\nenabled = true\npath = \"/var/lib/orientd/cal.state\"\n",
       "persist.path: must differ from status.socket"},
      {"[status]\nsocket = \"/var/lib/orientd/cal.state.tmp\"\n[persist]\nenabled = true\npath = \"/var/lib/orientd/./cal.state\"\n",
       "persist.path: must differ from status.socket"},
      {"[run]\ncompute_lead_s = 0.04\ninput_guard_s = 0.02\n", "run.compute_lead_s: compute_lead_s + input_guard_s"},
      {"[io]\noutput = \"serial\"\n", "bad.toml:2:10: io.output: expected one of: stdout|none|can"},
      {"[can]\ninterface = \"can0; rm -rf /\"\n", "bad.toml:2:13: can.interface: expected a network interface name"},
      {"[can]\noutput_base_id = 2047\n", "bad.toml:2:18: can.output_base_id"},
      {"[sim]\nmotion = \"spin\"\n", "bad.toml:2:10: sim.motion"},
      // CAN identifiers: every set the daemon sends or hears needs its own.
      {"[can]\nhousekeeping_base_id = 0x185\n", "can.housekeeping_base_id: its IDs collide with can.output_base_id's"},
      {"[can]\ncommand_id = 0x1B8\n", "can.command_id: its IDs collide with can.housekeeping_base_id's"},
      {"[io]\ntrackers = \"can\"\n[tracker_link]\ncan_id1 = 0x1A0\ncan_id2 = 0x1A3\n",
       "tracker_link.can_id2: its IDs collide with tracker_link.can_id1's"},
      {"[io]\ntrackers = \"can\"\noutput = \"can\"\n[tracker_link]\ncan_id1 = 0x18E\n",
       "tracker_link.can_id1: its IDs collide with can.command_id's"},
      {"[io]\ntrackers = \"serial\"\n[tracker_link]\ntime = \"fc_time\"\n",
       "tracker_link.time: \"fc_time\" needs the flight computer's time sync"},
      {"[tracker_link]\ntime = \"fc_time\"\n", "tracker_link.time: \"fc_time\" is for real tracker links"},
      {"[tracker_link]\ntime = \"gps\"\n", "bad.toml:2:8: tracker_link.time: expected one of: arrival|fc_time"},
      {"", "empty configuration"},
      {"\x7f\x45\x4c\x46\x02\x01\x01\x00\x00", "bad.toml"},
      {"\xff\xfe\xfa garbage \x01\x02", "bad.toml:1:"},
  };
  for (const auto& c : cases) {
    const auto r = load_config_text(c.text, "bad.toml");
    ASSERT_FALSE(r.ok()) << c.text;
    std::string all;
    for (const auto& e : r.errors) all += e.format() + "\n";
    EXPECT_NE(all.find(c.must_contain), std::string::npos) << "input:\n" << c.text << "\nmessages:\n" << all;
  }
}

TEST(Config, NulByteIsRejected) {
  const std::string text("[predictor]\norder = 1\0\0", 24);
  EXPECT_FALSE(load_config_text(text, "nul.toml").ok());
}

TEST(Config, EveryKeyIsDocumented) {
  std::ifstream in(std::string(ORIENTD_SOURCE_DIR) + "/docs/config.md");
  ASSERT_TRUE(in) << "docs/config.md missing";
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string doc = ss.str();
  for (const auto& k : config_keys()) {
    const std::string row = "| `" + k.key + "` | " + k.type + " | " + k.unit + " | `" + k.default_value + "` | " + k.range + " |";
    EXPECT_NE(doc.find(row), std::string::npos) << "docs/config.md lacks or has a stale row for " << k.key << ":\n" << row;
  }
}

// Within the documented norm tolerance (1e-6) a quaternion or unit vector is accepted even when
// an element is just past 1; beyond it, refused.
TEST(Config, UnitNormToleranceAppliesToElementsToo) {
  EXPECT_TRUE(load_config_text("[fusion]\nlambda_ground = [1.0000001, 0, 0, 0]\n", "q.toml").ok());
  EXPECT_TRUE(load_config_text("[gyro.sensor1]\naxis = [1.0000001, 0, 0]\n", "a.toml").ok());
  EXPECT_FALSE(load_config_text("[fusion]\nlambda_ground = [1.00001, 0, 0, 0]\n", "q.toml").ok());
}

// A config path that is not a regular file is refused at once with what it is: a directory, a
// FIFO with no writer (which used to hang the daemon) and /dev/zero (which used to be read 2 GB).
TEST(Config, NonRegularConfigPathsAreRefusedAtOnce) {
  const std::string d = ::testing::TempDir() + "/config_paths";
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d + "/dir.toml");
  ASSERT_EQ(mkfifo((d + "/fifo.toml").c_str(), 0600), 0);
  const struct {
    std::string path, says;
  } cases[] = {{d + "/dir.toml", "is a directory"},
               {d + "/fifo.toml", "not a regular file"},
               {"/dev/zero", "not a regular file"},
               {d + "/missing.toml", "cannot open: No such file or directory"}};
  for (const auto& c : cases) {
    const ConfigResult r = load_config_file(c.path);
    ASSERT_FALSE(r.ok()) << c.path;
    EXPECT_NE(r.errors.front().format().find(c.says), std::string::npos) << r.errors.front().format();
  }
  {
    std::ofstream big(d + "/big.toml");
    big << "# " << std::string(2u << 20, 'x') << "\n";
  }
  const ConfigResult r = load_config_file(d + "/big.toml");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.errors.front().format().find("larger than a config file"), std::string::npos) << r.errors.front().format();
}

// `orientd run --set KEY=VALUE`: applied on top of the file, validated by the same registry, and
// every error names the override rather than a line of the file.
TEST(Config, CommandLineOverridesApplyOnTopAndNameThemselves) {
  const std::string text = "[run]\nduration_s = 30.0\n[sim]\nseed = 1\n";
  const auto r = load_config_text(text, "f.toml",
                                  {"run.duration_s=180", "sim.slew_start_s=60", "sim.motion=orbital", "run.status_interval_s=5"});
  ASSERT_TRUE(r.ok()) << r.errors.front().format();
  EXPECT_EQ(r.config.run.duration, Duration::from_s(180));
  EXPECT_EQ(r.config.sim.slew_start_s, 60.0);
  EXPECT_EQ(r.config.sim.seed, 1);  // the file's keys stay
  EXPECT_EQ(r.config.run.status_interval, Duration::from_s(5));
  EXPECT_EQ(r.config.sim.motion, SimMotion::kOrbital);  // a bare word is a string

  // Later overrides win, as on a command line.
  EXPECT_EQ(load_config_text(text, "f.toml", {"sim.seed=2", "sim.seed=3"}).config.sim.seed, 3);

  auto first_error = [&](std::vector<std::string> o) {
    const auto e = load_config_text(text, "f.toml", o);
    return e.ok() ? std::string("accepted") : e.errors.front().format();
  };
  EXPECT_EQ(first_error({"sim.slew_strat_s=60"}),
            "--set sim.slew_strat_s=60: sim.slew_strat_s: unknown key (keys of [sim]: motion, seed, max_rate_deg_s, "
            "slew_start_s, outlier_probability)");
  EXPECT_EQ(first_error({"run.status_interval_s=1000"}).rfind("--set run.status_interval_s=1000: run.status_interval_s: ", 0), 0u)
      << first_error({"run.status_interval_s=1000"});
  EXPECT_NE(first_error({"run.status_interval_s=1000"}).find("0.1"), std::string::npos);  // the allowed range
  EXPECT_EQ(first_error({"run.duration_s"}), "--set run.duration_s: expected KEY=VALUE (for example run.duration_s=60)");
  EXPECT_EQ(first_error({"=5"}), "--set =5: expected KEY=VALUE (for example run.duration_s=60)");
  EXPECT_NE(first_error({"run.duration_s=[1,"}).find("--set run.duration_s=[1,: run.duration_s: not a TOML value"), std::string::npos);
  EXPECT_NE(first_error({"run.duration_s=nan"}).find("--set run.duration_s=nan"), std::string::npos);
  // A key whose table the file wrote as a value.
  EXPECT_NE(load_config_text("run = 5\n", "f.toml", {"run.duration_s=10"}).errors.front().format().find("run is not a table"),
            std::string::npos);
}
