#include "io/csv_stream.hpp"

#include <cerrno>
#include <cstring>

namespace orientd::io {

CsvLineStream::CsvLineStream(const std::string& path, std::string_view header, std::size_t columns)
    : path_(path), columns_(columns), f_(std::fopen(path.c_str(), "re"), &std::fclose) {
  if (!f_) {
    error_ = path + ": cannot open: " + std::strerror(errno);
    done_ = true;
    return;
  }
  // The header.
  int c;
  line_.clear();
  while ((c = std::fgetc(f_.get())) != EOF && c != '\n') line_.push_back(static_cast<char>(c));
  line_no_ = 1;
  if (!line_.empty() && line_.back() == '\r') line_.pop_back();
  if (line_.empty() && c == EOF) {
    error_ = path + ":1: empty file (expected header '" + std::string(header) + "')";
    done_ = true;
    return;
  }
  if (line_.compare(0, header.size(), header) != 0 || (line_.size() > header.size() && line_[header.size()] != ',')) {
    error_ = path + ":1: header must start with '" + std::string(header) + "'";
    done_ = true;
  }
}

bool CsvLineStream::next(const std::string_view*& fields) {
  if (done_) return false;
  line_.clear();
  int c;
  while ((c = std::fgetc(f_.get())) != EOF && c != '\n') line_.push_back(static_cast<char>(c));
  if (c == EOF && line_.empty()) {
    done_ = true;
    if (std::ferror(f_.get())) error_ = where() + ": read error";
    else if (rows_ == 0) error_ = path_ + ":2: no rows after the header";
    return false;
  }
  ++line_no_;
  if (!line_.empty() && line_.back() == '\r') line_.pop_back();
  if (line_.empty()) {
    fail("empty line");
    done_ = true;
    return false;
  }
  const std::size_t n = split_fields(line_, fields_, 16);
  if (n < columns_) {
    fail("expected " + std::to_string(columns_) + " columns, got " + std::to_string(n));
    done_ = true;
    return false;
  }
  ++rows_;
  fields = fields_;
  return true;
}

GyroCsvStream::GyroCsvStream(const std::string& path, Duration max_jump) : lines_(path, kGyroHeader, 4), max_jump_(max_jump) {}

bool GyroCsvStream::next(GyroSample& s) {
  const std::string_view* f = nullptr;
  if (!lines_.next(f)) return false;
  if (const Status r = parse_gyro_row(f, s); !r) return lines_.fail(r.message()), false;
  if (have_prev_ && s.t <= prev_)
    return lines_.fail("t_s " + format_seconds(s.t) + " is not after the previous row's " + format_seconds(prev_) +
                       " (rows must be in time order)"),
           false;
  if (have_prev_ && s.t - prev_ > max_jump_)
    return lines_.fail("t_s " + format_seconds(s.t) + " jumps " + format_seconds(Timestamp{} + (s.t - prev_)) +
                       " s past the previous row (more than " + format_seconds(Timestamp{} + max_jump_) +
                       " s: a stamp in the future?)"),
           false;
  have_prev_ = true;
  prev_ = s.t;
  return true;
}

TrackerCsvStream::TrackerCsvStream(const std::string& path) : lines_(path, kTrackersHeader, 8) {}

bool TrackerCsvStream::next(TrackerSample& s) {
  const std::string_view* f = nullptr;
  if (!lines_.next(f)) return false;
  if (const Status r = parse_tracker_row(f, s); !r) return lines_.fail(r.message()), false;
  if (have_prev_ && s.t_arrival < prev_arrival_)
    return lines_.fail("t_arrival_s " + format_seconds(s.t_arrival) + " is before the previous row's " +
                       format_seconds(prev_arrival_) + " (rows must be in arrival order)"),
           false;
  have_prev_ = true;
  prev_arrival_ = s.t_arrival;
  return true;
}

}  // namespace orientd::io
