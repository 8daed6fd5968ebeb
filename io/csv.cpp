#include "io/csv.hpp"

#include <charconv>
#include <cinttypes>
#include <cmath>
#include <fstream>
#include <memory>

namespace orientd::io {
namespace {

// Splits a line on commas into at most `max` fields; returns the count (more fields are ignored).
std::size_t split(std::string_view line, std::string_view* fields, std::size_t max) {
  std::size_t n = 0;
  std::size_t start = 0;
  while (n < max) {
    const std::size_t comma = line.find(',', start);
    fields[n++] = line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start);
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return n;
}

bool parse_double(std::string_view s, double& out) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  if (s.empty()) return false;
  if (s.front() == '+') s.remove_prefix(1);
  const auto r = std::from_chars(s.data(), s.data() + s.size(), out);
  return r.ec == std::errc() && r.ptr == s.data() + s.size() && std::isfinite(out);
}

bool parse_int(std::string_view s, long& out) {
  while (!s.empty() && (s.back() == '\r' || s.back() == ' ')) s.remove_suffix(1);
  const auto r = std::from_chars(s.data(), s.data() + s.size(), out);
  return !s.empty() && r.ec == std::errc() && r.ptr == s.data() + s.size();
}

// Reads `path` line by line; checks the header's first columns; calls row(fields) for
// each data line, which returns a Status. Blank lines are errors too (a truncated file should not pass silently), except
// a final newline.
template <class Row>
Status read_lines(const std::string& path, std::string_view expected_header, std::size_t columns, Row&& row) {
  std::ifstream in(path);
  if (!in) return Status::failure(path + ": cannot open");
  std::string line;
  if (!std::getline(in, line)) return Status::failure(path + ":1: empty file (expected header '" + std::string(expected_header) + "')");
  if (!line.empty() && line.back() == '\r') line.pop_back();
  if (line.compare(0, expected_header.size(), expected_header) != 0 ||
      (line.size() > expected_header.size() && line[expected_header.size()] != ','))
    return Status::failure(path + ":1: header must start with '" + std::string(expected_header) + "'");
  std::string_view fields[24];
  long lineno = 1;
  while (std::getline(in, line)) {
    ++lineno;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) return Status::failure(path + ":" + std::to_string(lineno) + ": empty line");
    const std::size_t n = split(line, fields, 24);
    if (n < columns)
      return Status::failure(path + ":" + std::to_string(lineno) + ": expected " + std::to_string(columns) + " columns, got " +
             std::to_string(n));
    if (const Status r = row(fields); !r) return r.prefixed(path + ":" + std::to_string(lineno) + ": ");
  }
  return {};
}

Status parse_quat(const std::string_view* f, Quat& q) {
  double v[4];
  for (int i = 0; i < 4; ++i)
    if (!parse_double(f[i], v[i])) {
      return Status::failure("q" + std::to_string(i) + " is not a finite number: '" + std::string(f[i]) + "'");
    }
  q = quat_wxyz(v[0], v[1], v[2], v[3]);
  return {};
}

Status parse_vec3(const std::string_view* f, const char* name, Vec3& w) {
  for (int i = 0; i < 3; ++i)
    if (!parse_double(f[i], w[i])) {
      return Status::failure(std::string(name) + std::to_string(i + 1) + " is not a finite number: '" + std::string(f[i]) + "'");
    }
  return {};
}

}  // namespace

std::size_t split_fields(std::string_view line, std::string_view* fields, std::size_t max) { return split(line, fields, max); }

bool parse_seconds(std::string_view s, Timestamp& out) {
  while (!s.empty() && (s.front() == ' ')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\r')) s.remove_suffix(1);
  bool neg = false;
  if (!s.empty() && (s.front() == '-' || s.front() == '+')) {
    neg = s.front() == '-';
    s.remove_prefix(1);
  }
  if (s.empty()) return false;
  const std::size_t dot = s.find('.');
  const std::string_view ip = s.substr(0, dot);
  std::string_view fp = dot == std::string_view::npos ? std::string_view{} : s.substr(dot + 1);
  if (ip.empty() && fp.empty()) return false;
  std::int64_t sec = 0;
  if (!ip.empty()) {
    const auto r = std::from_chars(ip.data(), ip.data() + ip.size(), sec);
    if (r.ec != std::errc() || r.ptr != ip.data() + ip.size() || sec > 9'000'000'000LL) return false;
  }
  std::int64_t frac = 0;
  int digits = 0;
  for (char c : fp) {
    if (c < '0' || c > '9') return false;
    if (digits < 9) {
      frac = frac * 10 + (c - '0');
      ++digits;
    }
  }
  while (digits < 9) {
    frac *= 10;
    ++digits;
  }
  const std::int64_t ns = sec * 1'000'000'000LL + frac;
  out = Timestamp::from_ns(neg ? -ns : ns);
  return true;
}

std::string format_seconds(Timestamp t) {
  char buf[40];
  const std::int64_t ns = t.ns();
  const std::int64_t a = ns < 0 ? -ns : ns;
  std::snprintf(buf, sizeof buf, "%s%" PRId64 ".%09" PRId64, ns < 0 ? "-" : "", a / 1000000000, a % 1000000000);
  return buf;
}

Status parse_gyro_row(const std::string_view* f, GyroSample& s) {
  if (!parse_seconds(f[0], s.t)) return Status::failure("t_s is not a time in seconds: '" + std::string(f[0]) + "'");
  for (int i = 0; i < 3; ++i)
    if (!parse_double(f[1 + i], s.u[i]))
      return Status::failure("u" + std::to_string(i + 1) + " is not a finite number: '" + std::string(f[1 + i]) + "'");
  return {};
}

Status parse_tracker_row(const std::string_view* f, TrackerSample& s) {
  if (!parse_seconds(f[0], s.t_exposure)) return Status::failure("t_exposure_s is not a time: '" + std::string(f[0]) + "'");
  if (!parse_seconds(f[1], s.t_arrival)) return Status::failure("t_arrival_s is not a time: '" + std::string(f[1]) + "'");
  long id = 0, valid = 0;
  if (!parse_int(f[2], id) || (id != 1 && id != 2)) return Status::failure("tracker must be 1 or 2: '" + std::string(f[2]) + "'");
  s.tracker = static_cast<int>(id);
  if (Status r = parse_quat(f + 3, s.q_inertial_from_st); !r) return r;
  if (!parse_int(f[7], valid) || (valid != 0 && valid != 1)) return Status::failure("valid must be 0 or 1: '" + std::string(f[7]) + "'");
  s.valid = valid == 1;
  return {};
}

Parsed<std::vector<GyroSample>> read_gyro_csv(const std::string& path) {
  Parsed<std::vector<GyroSample>> p;
  p.status = read_lines(path, kGyroHeader, 4, [&](const std::string_view* f) -> Status {
    GyroSample s;
    if (Status r = parse_gyro_row(f, s); !r) return r;
    p.value.push_back(s);
    return {};
  });
  return p;
}

Parsed<std::vector<TrackerSample>> read_trackers_csv(const std::string& path) {
  Parsed<std::vector<TrackerSample>> p;
  p.status = read_lines(path, kTrackersHeader, 8, [&](const std::string_view* f) -> Status {
    TrackerSample s;
    if (Status r = parse_tracker_row(f, s); !r) return r;
    p.value.push_back(s);
    return {};
  });
  return p;
}

Parsed<std::vector<TruthSample>> read_truth_csv(const std::string& path) {
  Parsed<std::vector<TruthSample>> p;
  p.status = read_lines(path, "t_s,q0,q1,q2,q3,wx,wy,wz", 8, [&](const std::string_view* f) -> Status {
    TruthSample s;
    if (!parse_seconds(f[0], s.t)) return Status::failure("t_s is not a time: '" + std::string(f[0]) + "'");
    if (Status r = parse_quat(f + 1, s.q_inertial_from_body); !r) return r;
    if (Status r = parse_vec3(f + 5, "w", s.omega_body_rad_s); !r) return r;
    p.value.push_back(s);
    return {};
  });
  return p;
}

Parsed<std::vector<EstimatorOutput>> read_output_csv(const std::string& path) {
  Parsed<std::vector<EstimatorOutput>> p;
  // The 1σ columns are read when the header names them (files written before they existed, or
  // by other tools, have only the first ten columns).
  bool with_sigma = false;
  if (std::ifstream head(path); head) {
    std::string line;
    std::getline(head, line);
    with_sigma = line.rfind(kOutputHeaderWithSigma, 0) == 0;
  }
  p.status = read_lines(path, "t_s,q0,q1,q2,q3,wx,wy,wz,source,window", with_sigma ? 19 : 10,
                       [&](const std::string_view* f) -> Status {
    EstimatorOutput o;
    if (!parse_seconds(f[0], o.t)) return Status::failure("t_s is not a time: '" + std::string(f[0]) + "'");
    if (Status r = parse_quat(f + 1, o.q_inertial_from_body); !r) return r;
    if (Status r = parse_vec3(f + 5, "w", o.omega_body_rad_s); !r) return r;
    const std::string_view src = f[8];
    if (src == "predict") o.source = OutputSource::kPredict;
    else if (src == "gyro") o.source = OutputSource::kGyro;
    else if (src == "single") o.source = OutputSource::kSingle;
    else if (src == "none") o.source = OutputSource::kNone;
    else return Status::failure("source must be predict|gyro|single|none: '" + std::string(src) + "'");
    long w = 0;
    if (!parse_int(f[9], w) || w < 0 || w > 1000) return Status::failure("window is not a count: '" + std::string(f[9]) + "'");
    o.window = static_cast<int>(w);
    if (with_sigma) {
      if (Status r = parse_vec3(f + 13, "sigma_att_", o.sigma_attitude_rad); !r) return r;
      if (Status r = parse_vec3(f + 16, "sigma_w", o.sigma_rate_rad_s); !r) return r;
      if (o.sigma_attitude_rad.minCoeff() < 0.0 || o.sigma_rate_rad_s.minCoeff() < 0.0)
        return Status::failure("a 1 sigma column is negative");
    }
    p.value.push_back(o);
    return {};
  });
  return p;
}

void write_gyro_header(std::FILE* f) { std::fputs("t_s,u1,u2,u3\n", f); }
void write_gyro_row(std::FILE* f, const GyroSample& s, bool exact) {
  if (exact) std::fprintf(f, "%s,%.17g,%.17g,%.17g\n", format_seconds(s.t).c_str(), s.u[0], s.u[1], s.u[2]);
  else std::fprintf(f, "%s,%.6f,%.6f,%.6f\n", format_seconds(s.t).c_str(), s.u[0], s.u[1], s.u[2]);
}
void write_trackers_header(std::FILE* f) { std::fputs("t_exposure_s,t_arrival_s,tracker,q0,q1,q2,q3,valid\n", f); }
void write_trackers_row(std::FILE* f, const TrackerSample& s, bool exact) {
  const Quat& q = s.q_inertial_from_st;
  const std::string te = format_seconds(s.t_exposure), ta = format_seconds(s.t_arrival);
  if (exact)
    std::fprintf(f, "%s,%s,%d,%.17g,%.17g,%.17g,%.17g,%d\n", te.c_str(), ta.c_str(), s.tracker, q.w(), q.x(), q.y(), q.z(),
                 s.valid ? 1 : 0);
  else
    std::fprintf(f, "%s,%s,%d,%.15f,%.15f,%.15f,%.15f,%d\n", te.c_str(), ta.c_str(), s.tracker, q.w(), q.x(), q.y(), q.z(),
                 s.valid ? 1 : 0);
}
void write_truth_header(std::FILE* f) { std::fputs("t_s,q0,q1,q2,q3,wx,wy,wz\n", f); }
void write_truth_row(std::FILE* f, const TruthSample& s) {
  const Quat& q = s.q_inertial_from_body;
  const Vec3& w = s.omega_body_rad_s;
  std::fprintf(f, "%s,%.15f,%.15f,%.15f,%.15f,%.12e,%.12e,%.12e\n", format_seconds(s.t).c_str(), q.w(), q.x(), q.y(),
               q.z(), w.x(), w.y(), w.z());
}
void write_output_header(std::FILE* f) {
  std::fprintf(f, "%s\n", kOutputHeaderWithSigma);
}
void write_output_row(std::FILE* f, const EstimatorOutput& o) {
  const Quat& q = o.q_inertial_from_body;
  const Vec3& w = o.omega_body_rad_s;
  const Vec3& sa = o.sigma_attitude_rad;
  const Vec3& sr = o.sigma_rate_rad_s;
  std::fprintf(f, "%s,%.15f,%.15f,%.15f,%.15f,%.12e,%.12e,%.12e,%s,%d,%u,%.3f,%u,%.4e,%.4e,%.4e,%.4e,%.4e,%.4e\n",
               format_seconds(o.t).c_str(), q.w(), q.x(), q.y(), q.z(), w.x(), w.y(), w.z(), to_string(o.source), o.window,
               o.flags, o.epoch_age.to_seconds(), o.sequence, sa.x(), sa.y(), sa.z(), sr.x(), sr.y(), sr.z());
}

}  // namespace orientd::io
