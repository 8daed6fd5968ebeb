// TOML → OrientdConfig, validating every key against the registry (config/schema.cpp).
#include <fcntl.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <toml++/toml.h>

#include "config/orientd_config.hpp"
#include "config/schema.hpp"
#include "io/serial_port.hpp"  // the supported speeds (header only: config does not link io)

namespace orientd {
namespace {

using config_detail::Kind;
using config_detail::KeySpec;

std::string where(const std::string& name, const toml::source_region& r) {
  if (r.path && !r.path->empty() && *r.path != name) return *r.path;  // a command-line --set
  if (r.begin.line == 0) return name;
  return name + ":" + std::to_string(r.begin.line) + ":" + std::to_string(r.begin.column);
}

std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.12g", v);
  return b;
}

const char* type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::table: return "table";
    case toml::node_type::array: return "array";
    case toml::node_type::string: return "string";
    case toml::node_type::integer: return "integer";
    case toml::node_type::floating_point: return "float";
    case toml::node_type::boolean: return "boolean";
    case toml::node_type::date: return "date";
    case toml::node_type::time: return "time";
    case toml::node_type::date_time: return "date-time";
    default: return "nothing";
  }
}

std::string allowed(const KeySpec& s) {
  switch (s.kind) {
    case Kind::kBool: return "true or false";
    case Kind::kInt: return "an integer in [" + fmt(s.min) + ", " + fmt(s.max) + "]";
    case Kind::kDouble: return "a number in [" + fmt(s.min) + ", " + fmt(s.max) + "] " + std::string(s.unit);
    case Kind::kDuration: return "seconds in [" + fmt(s.min) + ", " + fmt(s.max) + "]";
    case Kind::kVec3: return "an array of 3 numbers, each in [" + fmt(s.min) + ", " + fmt(s.max) + "] " + std::string(s.unit);
    case Kind::kUnitVec3: return "an array of 3 numbers forming a unit vector";
    case Kind::kQuat: return "an array [q0, q1, q2, q3] of unit norm";
    case Kind::kEnum: return "one of: " + std::string(s.choices);
    case Kind::kPath: return "an absolute path (printable characters, at most 1024)";
    case Kind::kIfName: return "a network interface name (1..15 of A-Z a-z 0-9 _ . -)";
  }
  return {};
}

// A config file is at most this large (the shipped ones are a few KiB).
constexpr long kMaxConfigBytes = 1 << 20;

// How far from 1 the norm of a configured unit vector or quaternion may be (it is normalised).
constexpr double kUnitNormTolerance = 1e-6;

bool number(const toml::node& n, double& v) {
  if (!n.is_number()) return false;
  const std::optional<double> x = n.value<double>();
  if (!x || !std::isfinite(*x)) return false;
  v = *x;
  return true;
}

class Loader {
 public:
  Loader(const std::string& name, ConfigResult& r) : name_(name), r_(r) {}

  static bool known_key(const std::string& key) { return find(key) != nullptr; }
  static std::string suggestion(const std::string& key) {
    const auto dot = key.rfind('.');
    const std::string section = dot == std::string::npos ? "" : key.substr(0, dot);
    std::string keys;
    for (const auto& s : config_detail::key_specs()) {
      const auto sd = s.key.rfind('.');
      if (s.key.substr(0, sd) == section) keys += (keys.empty() ? "" : ", ") + std::string(s.key.substr(sd + 1));
    }
    return keys.empty() ? "" : " (keys of [" + section + "]: " + keys + ")";
  }

  void walk(const toml::table& t, const std::string& prefix) {
    for (const auto& [k, node] : t) {
      const std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
      if (const auto* sub = node.as_table()) {
        if (!is_section(key)) {
          error(where(name_, k.source()), key, "unknown table");
          continue;
        }
        walk(*sub, key);
        continue;
      }
      const KeySpec* spec = find(key);
      if (!spec) {
        error(where(name_, k.source()), key, "unknown key" + suggestion(key));
        continue;
      }
      apply(*spec, node, key);
    }
  }

 private:
  static bool is_section(const std::string& key) {
    for (const auto& s : config_detail::key_specs())
      if (s.key.size() > key.size() && s.key.compare(0, key.size(), key) == 0 && s.key[key.size()] == '.') return true;
    return false;
  }
  static const KeySpec* find(const std::string& key) {
    for (const auto& s : config_detail::key_specs())
      if (s.key == key) return &s;
    return nullptr;
  }
  void error(const std::string& w, const std::string& key, const std::string& msg) {
    r_.errors.push_back({w, key, msg});
  }
  void bad(const toml::node& n, const KeySpec& s, const std::string& key, const std::string& got) {
    error(where(name_, n.source()), key, "expected " + allowed(s) + ", got " + got);
  }

  void apply(const KeySpec& s, const toml::node& n, const std::string& key) {
    void* f = s.field(r_.config);
    double v = 0;
    switch (s.kind) {
      case Kind::kBool:
        if (auto b = n.as_boolean()) *static_cast<bool*>(f) = b->get();
        else bad(n, s, key, type_name(n));
        return;
      case Kind::kInt: {
        const auto i = n.as_integer();
        if (!i) return bad(n, s, key, type_name(n));
        const auto iv = i->get();
        if (static_cast<double>(iv) < s.min || static_cast<double>(iv) > s.max) return bad(n, s, key, std::to_string(iv));
        *static_cast<int*>(f) = static_cast<int>(iv);
        return;
      }
      case Kind::kDouble:
      case Kind::kDuration:
        if (!number(n, v)) return bad(n, s, key, type_name(n));
        if (v < s.min || v > s.max) return bad(n, s, key, fmt(v));
        // Durations are kept in whole nanoseconds, and none of them is meaningful below 1 µs:
        // 1e-9 s would silently become a 1 ns run, a smaller one zero ("until SIGTERM").
        if (s.kind == Kind::kDuration && v != 0.0 && v < 1e-6) return bad(n, s, key, fmt(v) + " (below 1 µs)");
        if (s.kind == Kind::kDouble) *static_cast<double*>(f) = v * s.scale;
        else *static_cast<Duration*>(f) = Duration::from_seconds(v);
        return;
      case Kind::kPath: {
        const auto str = n.as_string();
        if (!str) return bad(n, s, key, type_name(n));
        const std::string& val = str->get();
        bool printable = !val.empty() && val.size() <= 1024 && val[0] == '/';
        for (const char ch : val) printable = printable && static_cast<unsigned char>(ch) >= 0x20 && ch != 0x7f;
        if (!printable) return bad(n, s, key, "'" + val.substr(0, 64) + "'");
        *static_cast<std::string*>(f) = val;
        return;
      }
      case Kind::kIfName: {
        const auto str = n.as_string();
        if (!str) return bad(n, s, key, type_name(n));
        const std::string& val = str->get();
        bool ok = !val.empty() && val.size() <= 15;
        for (const char ch : val)
          ok = ok && ((ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') || ch == '_' || ch == '.' || ch == '-');
        if (!ok) return bad(n, s, key, "'" + val.substr(0, 32) + "'");
        *static_cast<std::string*>(f) = val;
        return;
      }
      case Kind::kEnum: {
        const auto str = n.as_string();
        if (!str) return bad(n, s, key, type_name(n));
        const std::string val = str->get();
        std::string_view choices = s.choices;
        int index = 0, found = -1;
        while (!choices.empty()) {
          const auto bar = choices.find('|');
          if (choices.substr(0, bar) == val) found = index;
          ++index;
          choices = bar == std::string_view::npos ? std::string_view{} : choices.substr(bar + 1);
        }
        if (found < 0) return bad(n, s, key, "'" + val + "'");
        s.set_choice(f, found);
        return;
      }
      case Kind::kVec3:
      case Kind::kUnitVec3:
      case Kind::kQuat: {
        const std::size_t dim = s.kind == Kind::kQuat ? 4 : 3;
        const auto arr = n.as_array();
        if (!arr) return bad(n, s, key, type_name(n));
        if (arr->size() != dim) return bad(n, s, key, "an array of " + std::to_string(arr->size()));
        double c[4] = {0, 0, 0, 0};
        for (std::size_t i = 0; i < dim; ++i) {
          if (!number(*arr->get(i), c[i])) return bad(*arr->get(i), s, key, std::string("element of type ") + type_name(*arr->get(i)));
          // A unit vector or quaternion may have an element just past ±1 within its norm tolerance.
          const double slack = s.kind == Kind::kVec3 ? 0.0 : kUnitNormTolerance;
          if (c[i] < s.min - slack || c[i] > s.max + slack) return bad(*arr->get(i), s, key, "element " + fmt(c[i]));
        }
        if (s.kind == Kind::kVec3) {
          *static_cast<Vec3*>(f) = Vec3(c[0], c[1], c[2]) * s.scale;
        } else if (s.kind == Kind::kUnitVec3) {
          const Vec3 a(c[0], c[1], c[2]);
          if (std::fabs(a.norm() - 1.0) > kUnitNormTolerance) return bad(n, s, key, "norm " + fmt(a.norm()));
          *static_cast<Vec3*>(f) = a.normalized();
        } else {
          const Quat q = quat_wxyz(c[0], c[1], c[2], c[3]);
          if (!is_unit_quaternion(q, kUnitNormTolerance)) return bad(n, s, key, "norm " + fmt(q.norm()));
          *static_cast<Quat*>(f) = q.normalized();
        }
        return;
      }
    }
  }

  const std::string& name_;
  ConfigResult& r_;
};

// Checks that involve more than one key.
void check_consistency(const std::string& name, ConfigResult& r) {
  const auto& e = r.config.estimator;
  auto err = [&](const std::string& key, const std::string& msg) { r.errors.push_back({name, key, msg}); };
  if (e.predictor.m0 > e.predictor.m_max) err("predictor.m0", "must not exceed predictor.m_max");
  if (e.predictor.shortest_window != 0 &&
      (e.predictor.shortest_window <= e.predictor.order || e.predictor.shortest_window >= e.predictor.m_max))
    err("predictor.shortest_window", "must be 0 (off) or more than predictor.order and less than predictor.m_max");
  if (e.predictor.m0 <= e.predictor.order) err("predictor.m0", "must exceed predictor.order (a fit needs order + 1 epochs)");
  for (int i = 0; i < 3; ++i) {
    const auto& s = e.gyro.sensors[i];
    const std::string p = "gyro.sensor" + std::to_string(i + 1);
    if (s.valid_min >= s.valid_max) err(p + ".valid_min", "must be below " + p + ".valid_max");
  }
  Mat3 a;
  for (int i = 0; i < 3; ++i) a.row(i) = e.gyro.sensors[i].axis_ref.transpose();
  if (std::fabs(a.determinant()) < 0.1) err("gyro.sensor1.axis", "the three sensitive axes are (nearly) coplanar");
  if (e.gyro.filter.window <= e.gyro.filter.ma_window) err("gyro.filter.window_s", "must exceed gyro.filter.ma_window_s");
  if (e.gyro.max_gap.to_seconds() * e.gyro.nominal_rate_hz < 1.2)
    err("gyro.max_gap_s", "must be at least 1.2 nominal sample periods (1 / gyro.nominal_rate_hz)");
  if (e.gyro_history < e.limits.max_tracker_age + e.fusion.max_propagation)
    err("estimator.gyro_history_s", "must cover limits.max_tracker_age_s + fusion.max_propagation_s");
  if (e.fusion.max_propagation.ns() > 0 && e.fusion.pair_tolerance > e.fusion.max_propagation)
    err("fusion.pair_tolerance_s", "must not exceed fusion.max_propagation_s");

  const auto& run = r.config.run;
  const Duration period = Duration::from_seconds(1.0 / r.config.output.rate_hz);
  if (run.compute_lead + run.input_guard >= period / 2)
    err("run.compute_lead_s", "compute_lead_s + input_guard_s must be under half the output period");
  if (r.config.output.phase >= period) err("output.phase_s", "must be below the output period 1 / output.rate_hz");
  if (run.send_spin >= run.compute_lead) err("run.send_spin_s", "must be below run.compute_lead_s");
  {
    // Paths the daemon creates: a Unix socket address holds 107 bytes and a NUL; the state file
    // (and its temporary) must not be the status socket, or the first save would replace it.
    const std::string& sock = r.config.status.socket;
    if (sock.size() >= sizeof(sockaddr_un{}.sun_path))
      err("status.socket", std::to_string(sock.size()) + " bytes: a Unix socket path holds at most " +
                               std::to_string(sizeof(sockaddr_un{}.sun_path) - 1));
    const auto same = [](const std::string& x, const std::string& y) {
      return std::filesystem::path(x).lexically_normal() == std::filesystem::path(y).lexically_normal();
    };
    const std::string& state = r.config.persist.path;
    if (r.config.persist.enabled && (same(state, sock) || same(state + ".tmp", sock) || same(state + ".rejected", sock)))
      err("persist.path", "must differ from status.socket (with its .tmp and .rejected companions)");
  }
  const bool any_sim = r.config.io.gyro == GyroSourceKind::kSim || r.config.io.trackers == TrackerSourceKind::kSim;
  if (any_sim && (run.duration.ns() == 0 || run.duration > Duration::from_s(7200)))
    err("run.duration_s", "the built-in simulator (io.gyro or io.trackers = \"sim\") pre-computes its run: give 1..7200 s");
  {
    // CAN identifiers: every range the daemon sends or listens on, pairwise disjoint on one bus.
    const auto& c = r.config.can;
    const auto& tl = r.config.tracker_link;
    struct Range {
      const char* key;
      int first, count;
      bool on_fc_bus, used;
    };
    const bool can_out = r.config.io.output == OutputSinkKind::kCan;
    const bool can_trk = r.config.io.trackers == TrackerSourceKind::kCan;
    const bool shared_bus = tl.can_interface == c.interface;
    const Range ranges[] = {
        {"can.output_base_id", c.output_base_id, c.output_frames(), true, true},
        {"can.housekeeping_base_id", c.housekeeping_base_id, c.housekeeping_frames(), true, c.housekeeping},
        {"can.command_id", c.command_id, 1, true, c.inputs},
        {"can.time_sync_id", c.time_sync_id, 1, true, c.inputs},
        {"tracker_link.can_id1", tl.can_id1, 4, shared_bus || !can_out, can_trk},
        {"tracker_link.can_id2", tl.can_id2, 4, shared_bus || !can_out, can_trk},
    };
    for (std::size_t i = 0; i < std::size(ranges); ++i)
      for (std::size_t k = i + 1; k < std::size(ranges); ++k) {
        const Range &x = ranges[i], &y = ranges[k];
        if (!x.used || !y.used || x.on_fc_bus != y.on_fc_bus) continue;
        if (x.first < y.first + y.count && y.first < x.first + x.count)
          err(y.key, std::string("its IDs collide with ") + x.key + "'s (each set needs its own identifiers)");
      }
    if (tl.time == TrackerTimeSource::kFcTime) {
      if (r.config.io.trackers == TrackerSourceKind::kSim)
        err("tracker_link.time", "\"fc_time\" is for real tracker links (io.trackers = \"serial\" or \"can\")");
      if (!can_out || !c.inputs)
        err("tracker_link.time", "\"fc_time\" needs the flight computer's time sync: io.output = \"can\" and can.inputs = true");
    }
  }
  if (!io::supported_baud(r.config.tracker_link.baud))
    err("tracker_link.baud", "not a termios speed: use 9600, 19200, 38400, 57600, 115200, 230400, 460800, 500000, 576000, "
                             "921600, 1000000, 1152000, 1500000, 2000000, 2500000, 3000000 or 4000000");
  if (r.config.io.trackers == TrackerSourceKind::kSerial && r.config.tracker_link.device1 == r.config.tracker_link.device2)
    err("tracker_link.device2", "must differ from tracker_link.device1 (each tracker has its own line)");
  if (r.config.io.trigger == TriggerKind::kGpio &&
      r.config.gpio.timeout < Duration::from_seconds(2.0 / e.gyro.nominal_rate_hz))
    err("gpio.timeout_s", "must be at least two trigger periods (2 / gyro.nominal_rate_hz)");
  const std::pair<const char*, const ThreadConfig*> threads[] = {
      {"acquisition", &r.config.threads.acquisition}, {"trackers", &r.config.threads.trackers}, {"output", &r.config.threads.output}};
  for (const auto& [thread_name, t] : threads) {
    const std::string key = std::string("threads.") + thread_name + ".priority";
    if (t->policy == SchedPolicy::kOther && t->priority != 0) err(key, "must be 0 with policy \"other\"");
    if (t->policy != SchedPolicy::kOther && t->priority < 1) err(key, "must be 1..99 with policy \"fifo\" or \"rr\"");
  }
}


// `--set KEY=VALUE`: the key must be one of the registry's; VALUE is TOML, or a bare word taken as
// a string (`io.trigger=gpio`). The value keeps the override as its source, so a range error
// names the override rather than the file.
bool apply_override(toml::table& doc, const std::string& spec, std::vector<ConfigError>& errors) {
  const std::string origin = "--set " + spec;
  const auto eq = spec.find('=');
  auto fail = [&](const std::string& key, const std::string& why) {
    errors.push_back({origin, key, why});
    return false;
  };
  if (eq == std::string::npos || eq == 0) return fail("", "expected KEY=VALUE (for example run.duration_s=60)");
  const std::string key = spec.substr(0, eq), value = spec.substr(eq + 1);
  if (!Loader::known_key(key)) return fail(key, "unknown key" + Loader::suggestion(key));
  const bool bare_word = !value.empty() && value.find_first_of("\"'[]{}=#\n") == std::string::npos &&
                         (std::isalpha(static_cast<unsigned char>(value.front())) || value.front() == '/') &&
                         value != "true" && value != "false" && value != "inf" && value != "nan";
  toml::table parsed;
  try {
    parsed = toml::parse(bare_word ? "v = \"" + value + "\"" : "v = " + value, origin);
  } catch (const toml::parse_error& e) {
    return fail(key, "not a TOML value: " + value + " (" + std::string(e.description()) + ")");
  }
  toml::table* t = &doc;
  std::size_t b = 0;
  for (std::size_t dot = key.find('.'); dot != std::string::npos; b = dot + 1, dot = key.find('.', b)) {
    const std::string part = key.substr(b, dot - b);
    toml::node* n = t->get(part);
    if (!n) n = &t->insert(part, toml::table{}).first->second;
    if (!(t = n->as_table())) return fail(key, key.substr(0, dot) + " is not a table in the file");
  }
  parsed.get("v")->visit([&](auto&& v) { t->insert_or_assign(key.substr(b), std::move(v)); });
  return true;
}

}  // namespace

std::string ConfigError::format() const {
  return where + ": " + (key.empty() ? "" : key + ": ") + message;
}

ConfigResult load_config_text(std::string_view text, const std::string& name, const std::vector<std::string>& overrides) {
  ConfigResult r;
  if (text.find('\0') != std::string_view::npos) {
    r.errors.push_back({name, "", "binary data (NUL byte) is not TOML"});
    return r;
  }
  toml::table doc;
  try {
    doc = toml::parse(text, name);
  } catch (const toml::parse_error& e) {
    r.errors.push_back({where(name, e.source()), "", "syntax error: " + std::string(e.description())});
    return r;
  }
  if (doc.empty()) {
    r.errors.push_back({name, "", "empty configuration (write the keys you change; see docs/config.md)"});
    return r;
  }
  for (const std::string& o : overrides) apply_override(doc, o, r.errors);
  if (!r.ok()) return r;
  Loader(name, r).walk(doc, "");
  if (r.ok()) check_consistency(name, r);
  if (r.ok()) r.config.estimator = with_feed_rule(r.config.estimator, feed_rule(r.config));
  return r;
}

ConfigResult load_config_file(const std::string& path, const std::vector<std::string>& overrides) {
  ConfigResult r;
  auto fail = [&](const std::string& why) {
    r.errors.push_back({path, "", why});
    return r;
  };
  // Non-blocking, so a FIFO cannot hang start-up; a regular file only; bounded, so /dev/zero or
  // a huge file is refused before it is read.
  const int fd = open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return fail(std::string("cannot open: ") + std::strerror(errno));
  struct stat st {};
  if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    close(fd);
    return fail(S_ISDIR(st.st_mode) ? "is a directory, not a config file" : "is not a regular file (a FIFO, socket or device)");
  }
  if (st.st_size > kMaxConfigBytes) {
    close(fd);
    return fail(std::to_string(st.st_size) + " bytes: larger than a config file may be (" + std::to_string(kMaxConfigBytes) + ")");
  }
  std::string text(static_cast<std::size_t>(st.st_size), '\0');
  std::size_t got = 0;
  while (got < text.size()) {
    const ssize_t n = read(fd, text.data() + got, text.size() - got);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const std::string e = std::strerror(errno);
      close(fd);
      return fail("cannot read: " + e);
    }
    if (n == 0) break;
    got += static_cast<std::size_t>(n);
  }
  close(fd);
  text.resize(got);
  return load_config_text(text, path, overrides);
}

}  // namespace orientd
