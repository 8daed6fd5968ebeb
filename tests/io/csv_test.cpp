#include "io/csv.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

using namespace orientd;

namespace {
std::string write_tmp(const std::string& name, const std::string& text) {
  const std::string p = ::testing::TempDir() + name;
  std::ofstream(p) << text;
  return p;
}
}  // namespace

TEST(Csv, SecondsParseExactlyToNanoseconds) {
  Timestamp t;
  ASSERT_TRUE(io::parse_seconds("12.3456789", t));
  EXPECT_EQ(t.ns(), 12345678900);
  ASSERT_TRUE(io::parse_seconds("0.000000001", t));
  EXPECT_EQ(t.ns(), 1);
  ASSERT_TRUE(io::parse_seconds("7", t));
  EXPECT_EQ(t.ns(), 7000000000);
  EXPECT_FALSE(io::parse_seconds("1e3", t));
  EXPECT_FALSE(io::parse_seconds("", t));
  EXPECT_FALSE(io::parse_seconds("1.2.3", t));
  EXPECT_EQ(io::format_seconds(Timestamp::from_ns(12345678900)), "12.345678900");
}

TEST(Csv, MalformedRowsNameTheirLine) {
  const auto p = write_tmp("g.csv", "t_s,u1,u2,u3\n0.0,1,2,3\n0.1,1,x,3\n");
  const auto r = io::read_gyro_csv(p);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error.find(":3:"), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("u2"), std::string::npos) << r.error;

  const auto t = io::read_trackers_csv(write_tmp("t.csv", "t_exposure_s,t_arrival_s,tracker,q0,q1,q2,q3,valid\n1,2,3,1,0,0,0,1\n"));
  EXPECT_NE(t.error.find(":2: tracker must be 1 or 2"), std::string::npos) << t.error;
  const auto n = io::read_trackers_csv(write_tmp("n.csv", "t_exposure_s,t_arrival_s,tracker,q0,q1,q2,q3,valid\n1,2,1,nan,0,0,0,1\n"));
  EXPECT_NE(n.error.find(":2: q0"), std::string::npos) << n.error;
  const auto short_row = io::read_gyro_csv(write_tmp("s.csv", "t_s,u1,u2,u3\n0.0,1,2\n"));
  EXPECT_NE(short_row.error.find(":2: expected 4 columns"), std::string::npos) << short_row.error;
  const auto hdr = io::read_gyro_csv(write_tmp("h.csv", "time,u1\n"));
  EXPECT_NE(hdr.error.find(":1: header"), std::string::npos) << hdr.error;
  EXPECT_FALSE(io::read_gyro_csv(write_tmp("e.csv", "")).ok());
  EXPECT_FALSE(io::read_gyro_csv("/nonexistent/gyro.csv").ok());
}

TEST(Csv, OutputRoundTripsAndExtraColumnsAreAllowed) {
  const std::string p = ::testing::TempDir() + "o.csv";
  std::FILE* f = std::fopen(p.c_str(), "w");
  io::write_output_header(f);
  EstimatorOutput o;
  o.t = Timestamp::from_ns(100000000);
  o.q_inertial_from_body = exp_rotvec(Vec3(0.1, 0.2, 0.3));
  o.omega_body_rad_s = Vec3(1e-3, -2e-3, 3e-3);
  o.source = OutputSource::kPredict;
  o.window = 17;
  io::write_output_row(f, o);
  std::fclose(f);
  const auto r = io::read_output_csv(p);
  ASSERT_TRUE(r.ok()) << r.error;
  ASSERT_EQ(r.value.size(), 1u);
  EXPECT_EQ(r.value[0].t, o.t);
  EXPECT_EQ(r.value[0].window, 17);
  EXPECT_EQ(r.value[0].source, OutputSource::kPredict);
  EXPECT_LT(angle_between(r.value[0].q_inertial_from_body, o.q_inertial_from_body), 1e-14);
}
