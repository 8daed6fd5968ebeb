// The one error shape in orientd: success, or a failure with a message of one line saying what
// failed and why ("io.output = \"can\": vcan0: no such device"). [[nodiscard]], so a failure
// cannot be dropped by accident. Pure (no I/O), so every layer may use it.
#pragma once

#include <string>
#include <utility>

namespace orientd {

class [[nodiscard]] Status {
 public:
  Status() = default;  // success
  static Status failure(std::string message) { return Status(std::move(message)); }

  bool ok() const noexcept { return !failed_; }
  explicit operator bool() const noexcept { return ok(); }
  // "" on success.
  const std::string& message() const noexcept { return message_; }
  // The same failure with `context` in front ("io.trackers = \"serial\": " + message).
  Status prefixed(const std::string& context) const { return ok() ? Status() : failure(context + message_); }

 private:
  explicit Status(std::string message) : failed_(true), message_(std::move(message)) {
    if (message_.empty()) message_ = "failed (no reason given)";
  }
  bool failed_ = false;
  std::string message_;
};

}  // namespace orientd
