// The SPEC's CSV files (gyro.csv, trackers.csv, output.csv, truth.csv): one header line, comma
// separated, SI units, time in seconds on the daemon's monotonic timeline. Extra columns after
// the named ones are allowed and ignored on reading. Every malformed row is an error that names
// the file and line; nothing is silently skipped.
#pragma once

#include <cstdio>
#include <string>
#include <string_view>
#include <vector>

#include "pipeline/samples.hpp"
#include "pipeline/status.hpp"

namespace orientd::io {

template <class T>
struct Parsed {
  T value{};
  Status status;  // failure: "file:line: what"
  bool ok() const { return status.ok(); }
};

struct TruthSample {
  Timestamp t;
  Quat q_inertial_from_body;
  Vec3 omega_body_rad_s;
};

// Exact decimal seconds ("12.3456789") to nanoseconds, without floating-point rounding.
bool parse_seconds(std::string_view text, Timestamp& out);
std::string format_seconds(Timestamp t);

inline constexpr std::string_view kGyroHeader = "t_s,u1,u2,u3";
// output.csv as orientd writes it: the estimator's 1σ per body axis last (rad, rad/s; 0 = not stated).
inline constexpr const char* kOutputHeaderWithSigma =
    "t_s,q0,q1,q2,q3,wx,wy,wz,source,window,flags,epoch_age_s,seq,sigma_att_x,sigma_att_y,sigma_att_z,sigma_wx,sigma_wy,sigma_wz";
inline constexpr std::string_view kTrackersHeader = "t_exposure_s,t_arrival_s,tracker,q0,q1,q2,q3,valid";

// One data row's fields (at least 4 / 8) into a sample; false with `err` saying what is wrong.
Status parse_gyro_row(const std::string_view* fields, GyroSample& s);
Status parse_tracker_row(const std::string_view* fields, TrackerSample& s);
// Splits a line on commas into at most `max` fields; returns the count.
std::size_t split_fields(std::string_view line, std::string_view* fields, std::size_t max);

// Whole files into memory (tests, tools on short files); `orientd replay` streams instead
// (io/csv_stream.hpp).
Parsed<std::vector<GyroSample>> read_gyro_csv(const std::string& path);
Parsed<std::vector<TrackerSample>> read_trackers_csv(const std::string& path);
Parsed<std::vector<TruthSample>> read_truth_csv(const std::string& path);
Parsed<std::vector<EstimatorOutput>> read_output_csv(const std::string& path);

// Writers: rows go to an already open FILE (the caller owns it); headers are written by *_header.
// `exact` writes 17 significant digits, so reading the row back gives the same doubles bit for
// bit (recordings of the live daemon, which replay must reproduce byte for byte).
void write_gyro_header(std::FILE* f);
void write_gyro_row(std::FILE* f, const GyroSample& s, bool exact = false);
void write_trackers_header(std::FILE* f);
void write_trackers_row(std::FILE* f, const TrackerSample& s, bool exact = false);
void write_truth_header(std::FILE* f);
void write_truth_row(std::FILE* f, const TruthSample& s);
void write_output_header(std::FILE* f);
void write_output_row(std::FILE* f, const EstimatorOutput& o);

}  // namespace orientd::io
