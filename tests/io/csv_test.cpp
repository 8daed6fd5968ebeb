#include "io/csv.hpp"
#include "io/csv_stream.hpp"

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
  EXPECT_NE(r.status.message().find(":3:"), std::string::npos) << r.status.message();
  EXPECT_NE(r.status.message().find("u2"), std::string::npos) << r.status.message();

  const auto t = io::read_trackers_csv(write_tmp("t.csv", "t_exposure_s,t_arrival_s,tracker,q0,q1,q2,q3,valid\n1,2,3,1,0,0,0,1\n"));
  EXPECT_NE(t.status.message().find(":2: tracker must be 1 or 2"), std::string::npos) << t.status.message();
  const auto n = io::read_trackers_csv(write_tmp("n.csv", "t_exposure_s,t_arrival_s,tracker,q0,q1,q2,q3,valid\n1,2,1,nan,0,0,0,1\n"));
  EXPECT_NE(n.status.message().find(":2: q0"), std::string::npos) << n.status.message();
  const auto short_row = io::read_gyro_csv(write_tmp("s.csv", "t_s,u1,u2,u3\n0.0,1,2\n"));
  EXPECT_NE(short_row.status.message().find(":2: expected 4 columns"), std::string::npos) << short_row.status.message();
  const auto hdr = io::read_gyro_csv(write_tmp("h.csv", "time,u1\n"));
  EXPECT_NE(hdr.status.message().find(":1: header"), std::string::npos) << hdr.status.message();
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
  ASSERT_TRUE(r.ok()) << r.status.message();
  ASSERT_EQ(r.value.size(), 1u);
  EXPECT_EQ(r.value[0].t, o.t);
  EXPECT_EQ(r.value[0].window, 17);
  EXPECT_EQ(r.value[0].source, OutputSource::kPredict);
  EXPECT_LT(angle_between(r.value[0].q_inertial_from_body, o.q_inertial_from_body), 1e-14);
}

namespace {
// Reads a whole stream; returns its error ("" at a clean end) and the rows read.
template <class Stream, class Sample>
std::pair<std::string, int> drain(Stream& s) {
  Sample x;
  int n = 0;
  while (s.next(x)) ++n;
  return {s.error(), n};
}
}  // namespace

TEST(CsvStream, GyroRowsOutOfOrderOrInTheFutureStopWithTheirLine) {
  const auto back = write_tmp("back.csv", "t_s,u1,u2,u3\n0.0,1,2,3\n0.1,1,2,3\n0.05,1,2,3\n0.2,1,2,3\n");
  io::GyroCsvStream a(back, Duration::from_s(600));
  const auto [err_a, n_a] = drain<io::GyroCsvStream, GyroSample>(a);
  EXPECT_EQ(n_a, 2);
  EXPECT_NE(err_a.find("back.csv:4: t_s 0.050000000 is not after"), std::string::npos) << err_a;
  const auto dup = write_tmp("dup.csv", "t_s,u1,u2,u3\n0.0,1,2,3\n0.0,1,2,3\n");
  io::GyroCsvStream b(dup, Duration::from_s(600));
  const std::string err_b = drain<io::GyroCsvStream, GyroSample>(b).first;
  EXPECT_NE(err_b.find("dup.csv:3:"), std::string::npos) << err_b;
  const auto future = write_tmp("future.csv", "t_s,u1,u2,u3\n0.0,1,2,3\n1000000000.0,1,2,3\n");
  io::GyroCsvStream c(future, Duration::from_s(600));
  const auto [err_c, n_c] = drain<io::GyroCsvStream, GyroSample>(c);
  EXPECT_EQ(n_c, 1);
  EXPECT_NE(err_c.find("future.csv:3:"), std::string::npos) << err_c;
  EXPECT_NE(err_c.find("in the future"), std::string::npos) << err_c;
}

TEST(CsvStream, HeaderWithoutRowsIsAnError) {
  const auto empty = write_tmp("norows.csv", "t_s,u1,u2,u3\n");
  io::GyroCsvStream g(empty, Duration::from_s(600));
  const std::string err_g = drain<io::GyroCsvStream, GyroSample>(g).first;
  EXPECT_NE(err_g.find("norows.csv:2: no rows"), std::string::npos) << err_g;
  const auto t = write_tmp("tnorows.csv", "t_exposure_s,t_arrival_s,tracker,q0,q1,q2,q3,valid\n");
  io::TrackerCsvStream tr(t);
  const std::string err_t = drain<io::TrackerCsvStream, TrackerSample>(tr).first;
  EXPECT_NE(err_t.find("no rows"), std::string::npos) << err_t;
}

TEST(CsvStream, TrackerRowsMustBeInArrivalOrder) {
  const auto p = write_tmp("tr.csv",
                           "t_exposure_s,t_arrival_s,tracker,q0,q1,q2,q3,valid\n"
                           "0.0,1.0,1,1,0,0,0,1\n1.0,2.0,1,1,0,0,0,1\n0.5,1.5,2,1,0,0,0,1\n");
  io::TrackerCsvStream s(p);
  const auto [err, n] = drain<io::TrackerCsvStream, TrackerSample>(s);
  EXPECT_EQ(n, 2);
  EXPECT_NE(err.find("tr.csv:4: t_arrival_s 1.500000000 is before"), std::string::npos) << err;
}

TEST(CsvStream, ReadsWhatTheWholeFileReaderReads) {
  std::string text = "t_s,u1,u2,u3,extra\n";
  for (int k = 0; k < 1000; ++k) text += std::to_string(k) + ".5,1.25," + std::to_string(k) + ",3,x\n";
  const auto p = write_tmp("same.csv", text);
  const auto whole = io::read_gyro_csv(p);
  ASSERT_TRUE(whole.ok()) << whole.status.message();
  io::GyroCsvStream s(p, Duration::from_s(600));
  GyroSample g;
  std::size_t i = 0;
  while (s.next(g)) {
    ASSERT_LT(i, whole.value.size());
    EXPECT_EQ(g.t, whole.value[i].t);
    EXPECT_EQ(g.u, whole.value[i].u);
    ++i;
  }
  EXPECT_EQ(s.error(), "");
  EXPECT_EQ(i, whole.value.size());
}
