// Streaming readers of gyro.csv and trackers.csv for replay: one row in memory at a time, so a
// recording of any length replays in constant memory. Each row is validated as it is read, and
// so is the order the replay relies on; the first bad row stops the stream with an error naming
// file:line (nothing after it is used silently):
//   gyro.csv      t_s strictly increasing, and no jump further ahead than `max_jump` (a stamp
//                 in the future would otherwise ask the replay for outputs across the jump);
//   trackers.csv  rows in arrival order (t_arrival_s not decreasing).
// A file with a header and no rows is an error too.
#pragma once

#include <cstdio>
#include <memory>
#include <string>

#include "io/csv.hpp"

namespace orientd::io {

class CsvLineStream {
 public:
  CsvLineStream(const std::string& path, std::string_view header, std::size_t columns);
  // The next row's fields (valid until the next call); false at the end or on an error.
  bool next(const std::string_view*& fields);
  const std::string& error() const { return error_; }
  std::string where() const { return path_ + ":" + std::to_string(line_no_); }
  void fail(const std::string& what) { error_ = where() + ": " + what; }
  long rows() const { return rows_; }

 private:
  std::string path_;
  std::size_t columns_;
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> f_;
  std::string line_;
  std::string_view fields_[16];
  long line_no_ = 0, rows_ = 0;
  std::string error_;
  bool done_ = false;
};

class GyroCsvStream {
 public:
  GyroCsvStream(const std::string& path, Duration max_jump);
  bool next(GyroSample& s);
  const std::string& error() const { return lines_.error(); }

 private:
  CsvLineStream lines_;
  Duration max_jump_;
  bool have_prev_ = false;
  Timestamp prev_;
};

class TrackerCsvStream {
 public:
  explicit TrackerCsvStream(const std::string& path);
  bool next(TrackerSample& s);
  const std::string& error() const { return lines_.error(); }

 private:
  CsvLineStream lines_;
  bool have_prev_ = false;
  Timestamp prev_arrival_;
};

}  // namespace orientd::io
