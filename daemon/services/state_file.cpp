#include "daemon/services/state_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <sstream>

namespace orientd {
namespace {

std::string errno_text() { return std::strerror(errno); }

const char* file_kind(mode_t m) {
  if (S_ISDIR(m)) return "a directory";
  if (S_ISLNK(m)) return "a symbolic link";
  if (S_ISFIFO(m)) return "a FIFO";
  if (S_ISSOCK(m)) return "a socket";
  if (S_ISCHR(m) || S_ISBLK(m)) return "a device";
  return S_ISREG(m) ? "a regular file" : "not a file";
}

std::string num(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

bool write_all(int fd, const std::string& s) {
  std::size_t done = 0;
  while (done < s.size()) {
    const ssize_t n = write(fd, s.data() + done, s.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    done += static_cast<std::size_t>(n);
  }
  return true;
}

}  // namespace

std::uint32_t crc32_ieee(std::string_view data) {
  std::uint32_t c = 0xFFFFFFFFu;
  for (const char ch : data) {
    c ^= static_cast<std::uint8_t>(ch);
    for (int b = 0; b < 8; ++b) c = (c & 1u) ? (c >> 1) ^ 0xEDB88320u : c >> 1;
  }
  return ~c;
}

std::uint32_t ground_fingerprint(const EstimatorConfig& cfg) {
  std::string s;
  for (const auto& g : cfg.gyro.sensors)
    s += num(g.scale_per_rad_s) + " " + num(g.offset) + " " + num(g.axis_ref.x()) + " " + num(g.axis_ref.y()) + " " +
         num(g.axis_ref.z()) + "\n";
  const Quat& l = cfg.fusion.lambda_ground;
  s += num(l.w()) + " " + num(l.x()) + " " + num(l.y()) + " " + num(l.z()) + "\n";
  return crc32_ieee(s);
}

std::string encode_state(const PersistentState& st, std::uint32_t ground) {
  const auto& p = st.calibration.params;
  const auto& c = st.calibration;
  char g[16];
  std::snprintf(g, sizeof g, "%08x", ground);
  std::string s = "orientd-state 2\nground " + std::string(g) + "\n";
  s += "k " + num(p.scale_per_rad_s[0]) + " " + num(p.scale_per_rad_s[1]) + " " + num(p.scale_per_rad_s[2]) + "\n";
  s += "b " + num(p.offset[0]) + " " + num(p.offset[1]) + " " + num(p.offset[2]) + "\n";
  s += "offset_updates " + std::to_string(c.offset_updates[0]) + " " + std::to_string(c.offset_updates[1]) + " " +
       std::to_string(c.offset_updates[2]) + "\n";
  s += "scale_updates " + std::to_string(c.scale_updates[0]) + " " + std::to_string(c.scale_updates[1]) + " " +
       std::to_string(c.scale_updates[2]) + "\n";
  const Quat& l = st.lambda;
  s += "lambda " + num(l.w()) + " " + num(l.x()) + " " + num(l.y()) + " " + num(l.z()) + "\n";
  const auto& n = c.rate_noise;
  s += "rate_noise " + num(n.variance_ratio[0]) + " " + num(n.variance_ratio[1]) + " " + num(n.variance_ratio[2]) + " " +
       num(n.measured_s) + "\n";
  char crc[32];
  std::snprintf(crc, sizeof crc, "crc32 %08x\n", crc32_ieee(s));
  return s + crc;
}

Status decode_state(std::string_view text, const EstimatorConfig& cfg, PersistentState& out) {
  if (text.size() > 4096) return Status::failure("larger than any state file (" + std::to_string(text.size()) + " bytes)");
  const auto crc_pos = text.rfind("crc32 ");
  if (crc_pos == std::string_view::npos || (crc_pos > 0 && text[crc_pos - 1] != '\n'))
    return Status::failure("no checksum line (truncated or not a state file)");
  unsigned stored = 0;
  char tail = 0;
  const std::string crc_line(text.substr(crc_pos));
  if (std::sscanf(crc_line.c_str(), "crc32 %8x%c", &stored, &tail) != 2 || tail != '\n' || crc_pos + 15 != text.size())
    return Status::failure("malformed checksum line");
  char canonical[32];
  std::snprintf(canonical, sizeof canonical, "crc32 %08x\n", stored);
  if (crc_line != canonical) return Status::failure("malformed checksum line");
  if (crc32_ieee(text.substr(0, crc_pos)) != stored) return Status::failure("checksum mismatch (corrupt file)");

  std::istringstream in{std::string(text.substr(0, crc_pos))};
  std::string magic;
  int version = 0;
  if (!(in >> magic >> version) || magic != "orientd-state") return Status::failure("not an orientd state file");
  if (version != 1 && version != 2)
    return Status::failure("state format version " + std::to_string(version) + " (this build reads 1 and 2)");
  PersistentState s;
  std::string key;
  unsigned ground = 0;
  bool have[7] = {};
  have[6] = version == 1;  // version 1 has no rate_noise line: nothing measured
  auto& p = s.calibration.params;
  while (in >> key) {
    bool ok = true;
    if (key == "ground") ok = static_cast<bool>(in >> std::hex >> ground >> std::dec), have[0] = ok;
    else if (key == "k") ok = static_cast<bool>(in >> p.scale_per_rad_s[0] >> p.scale_per_rad_s[1] >> p.scale_per_rad_s[2]), have[1] = ok;
    else if (key == "b") ok = static_cast<bool>(in >> p.offset[0] >> p.offset[1] >> p.offset[2]), have[2] = ok;
    else if (key == "offset_updates")
      ok = static_cast<bool>(in >> s.calibration.offset_updates[0] >> s.calibration.offset_updates[1] >> s.calibration.offset_updates[2]),
      have[3] = ok;
    else if (key == "scale_updates")
      ok = static_cast<bool>(in >> s.calibration.scale_updates[0] >> s.calibration.scale_updates[1] >> s.calibration.scale_updates[2]),
      have[4] = ok;
    else if (key == "lambda") {
      double q[4];
      ok = static_cast<bool>(in >> q[0] >> q[1] >> q[2] >> q[3]);
      s.lambda = quat_wxyz(q[0], q[1], q[2], q[3]);
      have[5] = ok;
    } else if (key == "rate_noise" && version >= 2) {
      auto& n = s.calibration.rate_noise;
      ok = static_cast<bool>(in >> n.variance_ratio[0] >> n.variance_ratio[1] >> n.variance_ratio[2] >> n.measured_s), have[6] = ok;
    } else
      return Status::failure("unknown key '" + key + "'");
    if (!ok) return Status::failure("malformed value of '" + key + "'");
  }
  for (bool h : have)
    if (!h) return Status::failure("a key is missing");
  if (ground != ground_fingerprint(cfg))
    return Status::failure("learned against other ground values (the config's sensors or Lambda changed)");
  for (int i = 0; i < 3; ++i) {
    const auto& g = cfg.gyro.sensors[i];
    const double k = p.scale_per_rad_s[i], b = p.offset[i];
    if (!std::isfinite(k) || !std::isfinite(b)) return Status::failure("non-finite calibration value");
    if (std::fabs(k / g.scale_per_rad_s - 1.0) > 0.1)
      return Status::failure("scale factor of sensor " + std::to_string(i + 1) + " more than 10 % from ground");
    if (std::fabs(b - g.offset) > g.scale_per_rad_s * kRadPerDeg)
      return Status::failure("offset of sensor " + std::to_string(i + 1) + " more than 1 deg/s from ground");
  }
  for (int i = 0; i < 3; ++i) {
    const double r = s.calibration.rate_noise.variance_ratio[i];
    if (!(r > 0.0 && r <= kMaxRateNoiseRatio))
      return Status::failure("noise ratio of sensor " + std::to_string(i + 1) + " not in (0, 100]");
  }
  if (!(s.calibration.rate_noise.measured_s >= 0.0) || !std::isfinite(s.calibration.rate_noise.measured_s))
    return Status::failure("seconds behind the noise ratios not a finite figure >= 0");
  if (!is_unit_quaternion(s.lambda, 1e-9)) return Status::failure("Lambda is not a unit quaternion");
  if (angle_between(s.lambda, cfg.fusion.lambda_ground) > kRadPerDeg) return Status::failure("Lambda more than 1 deg from ground");
  out = s;
  return {};
}

Status save_state_atomic(const std::string& path, const PersistentState& s, std::uint32_t ground) {
  const std::string tmp = path + ".tmp";
  const auto slash = path.rfind('/');
  const std::string dir = slash == std::string::npos ? "." : path.substr(0, slash == 0 ? 1 : slash);
  // Only a regular file (or nothing) at the path is replaced: a symlink, socket, FIFO or device
  // there is not ours to overwrite, and saving stops with the reason until it is gone.
  struct stat st {};
  if (lstat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode))
    return Status::failure(path + " is " + file_kind(st.st_mode) + ", not a regular file: not replaced");
  // A temporary left by a crash, or planted, is removed (unlink removes a symlink, never its
  // target) and the new one created exclusively, so nothing but a fresh file of ours is written.
  if (unlink(tmp.c_str()) != 0 && errno != ENOENT) return Status::failure("cannot remove the old " + tmp + ": " + errno_text());
  const int fd = open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd < 0) return Status::failure("cannot create " + tmp + ": " + errno_text());
  const std::string text = encode_state(s, ground);
  if (!write_all(fd, text) || fsync(fd) != 0) {
    Status failed = Status::failure("cannot write " + tmp + ": " + errno_text());
    close(fd);
    unlink(tmp.c_str());
    return failed;
  }
  if (close(fd) != 0) return Status::failure("cannot close " + tmp + ": " + errno_text());
  if (rename(tmp.c_str(), path.c_str()) != 0) {
    Status failed = Status::failure("cannot rename " + tmp + " to " + path + ": " + errno_text());
    unlink(tmp.c_str());
    return failed;
  }
  const int dfd = open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd < 0) return Status::failure("cannot open " + dir + " to sync it: " + errno_text());
  const bool synced = fsync(dfd) == 0;
  close(dfd);
  if (!synced) return Status::failure("cannot sync " + dir + ": " + errno_text());
  return {};
}

StateLoad load_state(const std::string& path, const EstimatorConfig& cfg, PersistentState& out, std::string& error) {
  // Non-blocking and without following a symlink: a FIFO, device or link at the path is refused
  // at once instead of hanging start-up or reading without end.
  const int fd = open(path.c_str(), O_RDONLY | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    if (errno == ENOENT) return StateLoad::kMissing;
    error = path + ": cannot open: " + (errno == ELOOP ? std::string("it is a symbolic link") : errno_text());
    return StateLoad::kUnreadable;
  }
  struct stat st {};
  if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    error = path + " is " + file_kind(st.st_mode) + ", not a regular file";
    close(fd);
    return StateLoad::kUnreadable;
  }
  if (st.st_size > kMaxStateBytes) {
    error = path + ": " + std::to_string(st.st_size) + " bytes, more than a state file's " + std::to_string(kMaxStateBytes);
    close(fd);
    return StateLoad::kRejected;
  }
  std::string text(static_cast<std::size_t>(st.st_size), '\0');
  std::size_t got = 0;
  while (got < text.size()) {
    const ssize_t n = read(fd, text.data() + got, text.size() - got);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    got += static_cast<std::size_t>(n);
  }
  close(fd);
  text.resize(got);
  if (const Status decoded = decode_state(text, cfg, out); !decoded) {
    error = path + ": " + decoded.message();
    return StateLoad::kRejected;
  }
  return StateLoad::kLoaded;
}

Status set_aside_rejected(const std::string& path) {
  const std::string aside = rejected_path(path);
  if (rename(path.c_str(), aside.c_str()) != 0) return Status::failure("cannot rename " + path + " to " + aside + ": " + errno_text());
  return {};
}

}  // namespace orientd
